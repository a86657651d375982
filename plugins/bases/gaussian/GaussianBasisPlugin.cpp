// The gaussian basis plugin: a thin factory; the basis lives in koopman_lifting.
#include "koopman/lifting/GaussianBasis.h"
#include "koopman/plugin/BasisPluginAdapter.h"

#include <QObject>

using GaussianFactory = koopman::BasisPluginAdapter<koopman::GaussianBasis, false>;

class GaussianBasisPlugin : public QObject, public GaussianFactory {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID KOOPMAN_BASIS_PLUGIN_IID FILE "gaussian.json")
    Q_INTERFACES(koopman::BasisPlugin)
};

#include "GaussianBasisPlugin.moc"
