// The bilinear Koopman model plugin: a thin factory, the model lives in koopman_models.
#include "koopman/plugin/KoopmanModelPlugin.h"

#include <QObject>

class BilinearModelPlugin : public QObject, public koopman::KoopmanModelPlugin {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID KOOPMAN_MODEL_PLUGIN_IID FILE "bilinear.json")
    Q_INTERFACES(koopman::ModelPlugin)
public:
    BilinearModelPlugin() : koopman::KoopmanModelPlugin(koopman::KoopmanKind::Bilinear) {}
};

#include "BilinearModelPlugin.moc"
