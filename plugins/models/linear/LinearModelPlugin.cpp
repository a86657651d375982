// The linear Koopman model plugin: a thin factory, the model lives in koopman_models.
#include "koopman/plugin/KoopmanModelPlugin.h"

#include <QObject>

class LinearModelPlugin : public QObject, public koopman::KoopmanModelPlugin {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID KOOPMAN_MODEL_PLUGIN_IID FILE "linear.json")
    Q_INTERFACES(koopman::ModelPlugin)
public:
    LinearModelPlugin() : koopman::KoopmanModelPlugin(koopman::KoopmanKind::Linear) {}
};

#include "LinearModelPlugin.moc"
