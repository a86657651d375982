// The sparse fourier basis plugin: a thin factory; the basis lives in koopman_lifting.
#include "koopman/lifting/SparseFourierBasis.h"
#include "koopman/plugin/BasisPluginAdapter.h"

#include <QObject>

using SparseFourierFactory = koopman::BasisPluginAdapter<koopman::SparseFourierBasis, false>;

class SparseFourierBasisPlugin : public QObject, public SparseFourierFactory {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID KOOPMAN_BASIS_PLUGIN_IID FILE "sparse_fourier.json")
    Q_INTERFACES(koopman::BasisPlugin)
};

#include "SparseFourierBasisPlugin.moc"
