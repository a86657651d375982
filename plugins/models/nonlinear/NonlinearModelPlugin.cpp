// The nonlinear Koopman model plugin: a thin factory, the model lives in koopman_models.
#include "koopman/plugin/KoopmanModelPlugin.h"

#include <QObject>

class NonlinearModelPlugin : public QObject, public koopman::KoopmanModelPlugin {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID KOOPMAN_MODEL_PLUGIN_IID FILE "nonlinear.json")
    Q_INTERFACES(koopman::ModelPlugin)
public:
    NonlinearModelPlugin() : koopman::KoopmanModelPlugin(koopman::KoopmanKind::Nonlinear) {}
};

#include "NonlinearModelPlugin.moc"
