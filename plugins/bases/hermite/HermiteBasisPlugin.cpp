// The hermite basis plugin: a thin factory; the basis lives in koopman_lifting.
#include "koopman/lifting/HermiteBasis.h"
#include "koopman/plugin/BasisPluginAdapter.h"

#include <QObject>

using HermiteFactory = koopman::BasisPluginAdapter<koopman::HermiteBasis, true>;

class HermiteBasisPlugin : public QObject, public HermiteFactory {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID KOOPMAN_BASIS_PLUGIN_IID FILE "hermite.json")
    Q_INTERFACES(koopman::BasisPlugin)
};

#include "HermiteBasisPlugin.moc"
