// The fourier basis plugin: a thin factory; the basis lives in koopman_lifting.
#include "koopman/lifting/FourierBasis.h"
#include "koopman/plugin/BasisPluginAdapter.h"

#include <QObject>

using FourierFactory = koopman::BasisPluginAdapter<koopman::FourierBasis, false>;

class FourierBasisPlugin : public QObject, public FourierFactory {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID KOOPMAN_BASIS_PLUGIN_IID FILE "fourier.json")
    Q_INTERFACES(koopman::BasisPlugin)
};

#include "FourierBasisPlugin.moc"
