// The Legendre basis as a Koopman Workbench plugin: the SDK's adapter turns the family's static
// dimension/create/load into the plugin interface; this file adds the QObject and metadata.
#include "LegendreBasis.h"

#include "koopman/plugin/BasisPluginAdapter.h"

#include <QObject>

// true: ψ leaves the degree-one terms out (P_1(v) = v is the variable itself).
using LegendreFactory = koopman::BasisPluginAdapter<legendre::LegendreBasis, true>;

class LegendreBasisPlugin : public QObject, public LegendreFactory {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID KOOPMAN_BASIS_PLUGIN_IID FILE "legendre.json")
    Q_INTERFACES(koopman::BasisPlugin)
};

#include "LegendreBasisPlugin.moc"
