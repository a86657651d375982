// The monomial basis plugin: a thin factory; the basis lives in koopman_lifting.
#include "koopman/lifting/MonomialBasis.h"
#include "koopman/plugin/BasisPluginAdapter.h"

#include <QObject>

using MonomialFactory = koopman::BasisPluginAdapter<koopman::MonomialBasis, true>;

class MonomialBasisPlugin : public QObject, public MonomialFactory {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID KOOPMAN_BASIS_PLUGIN_IID FILE "monomial.json")
    Q_INTERFACES(koopman::BasisPlugin)
};

#include "MonomialBasisPlugin.moc"
