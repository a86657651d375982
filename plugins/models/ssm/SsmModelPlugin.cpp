// The state-space baseline plugin: a thin factory, the model (N4SID) lives in koopman_models.
#include "koopman/plugin/StateSpaceModelPlugin.h"

#include <QObject>

class SsmModelPlugin : public QObject, public koopman::StateSpaceModelPlugin {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID KOOPMAN_MODEL_PLUGIN_IID FILE "ssm.json")
    Q_INTERFACES(koopman::ModelPlugin)
};

#include "SsmModelPlugin.moc"
