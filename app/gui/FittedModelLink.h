#pragma once
/// @file FittedModelLink.h
/// @brief Offers the fit selected in the Results table to the Serial panel's model overlay,
/// so a model just fitted can be watched against the rig without saving it first. The main
/// window only creates it; the panels keep not knowing each other.
#include "koopman/evaluation/FitRunner.h"

#include <QObject>

namespace kw {

class ResultsPanel;
class SerialPanel;

class FittedModelLink : public QObject {
    Q_OBJECT
public:
    FittedModelLink(ResultsPanel* results, SerialPanel* serial, koopman::PluginLookup plugins,
                    QObject* parent = nullptr);

private:
    void follow();

    ResultsPanel* results_;
    SerialPanel* serial_;
    koopman::PluginLookup plugins_;
};

} // namespace kw
