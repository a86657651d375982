// The five basis plugins of the build tree, loaded with QPluginLoader as the registry loads
// them: metadata read before instantiation, the interface behind the IID, and the factory
// answering exactly what the core families answer.
#include "TestSupport.h"

#include "koopman/Error.h"
#include "CoreBases.h"
#include "koopman/lifting/Dimensions.h"
#include "koopman/lifting/FourierBasis.h"
#include "koopman/lifting/GaussianBasis.h"
#include "koopman/lifting/HermiteBasis.h"
#include "koopman/lifting/MonomialBasis.h"
#include "koopman/lifting/SparseFourierBasis.h"
#include "koopman/plugin/BasisPlugin.h"
#include "koopman/schema/PluginMetadata.h"

#include <QDir>
#include <QJsonDocument>
#include <QObject>
#include <QPluginLoader>
#include <QtTest>

using namespace koopman;
using nlohmann::json;

namespace {

QString pluginFile(const QString& target) {
    const QDir dir(QStringLiteral(KW_PLUGIN_DIR));
    const QStringList found = dir.entryList({QStringLiteral("*%1.*").arg(target)}, QDir::Files);
    return found.isEmpty() ? QString() : dir.absoluteFilePath(found.first());
}

} // namespace

class BasisPluginsTest : public QObject {
    Q_OBJECT

private slots:
    void eachPlugin_data();
    void eachPlugin();
};

void BasisPluginsTest::eachPlugin_data() {
    QTest::addColumn<QString>("target");
    QTest::addColumn<QString>("id");
    QTest::addColumn<int>("maxDegree");
    QTest::addColumn<bool>("linearTerms");
    QTest::addColumn<quint64>("dimensionP7");
    QTest::newRow("monomial") << "kw_basis_monomial"
                              << "monomial" << MonomialBasis::kMaxDegree << true << quint64(35);
    QTest::newRow("hermite") << "kw_basis_hermite"
                             << "hermite" << HermiteBasis::kMaxDegree << true << quint64(35);
    QTest::newRow("gaussian") << "kw_basis_gaussian"
                              << "gaussian" << GaussianBasis::kMaxDegree << false << quint64(2);
    QTest::newRow("fourier") << "kw_basis_fourier"
                             << "fourier" << FourierBasis::kMaxDegree << false << quint64(78124);
    QTest::newRow("sparse-fourier")
        << "kw_basis_sparse_fourier"
        << "sparse-fourier" << SparseFourierBasis::kMaxDegree << false << quint64(119);
}

void BasisPluginsTest::eachPlugin() {
    QFETCH(QString, target);
    QFETCH(QString, id);
    QFETCH(int, maxDegree);
    QFETCH(bool, linearTerms);
    QFETCH(quint64, dimensionP7);

    const QString file = pluginFile(target);
    QVERIFY2(!file.isEmpty(), qPrintable(target + " not found in " KW_PLUGIN_DIR));
    QPluginLoader loader(file);
    // Metadata first, without instantiating.
    const QJsonObject raw = loader.metaData();
    QCOMPARE(raw.value(QStringLiteral("IID")).toString(), QStringLiteral(KOOPMAN_BASIS_PLUGIN_IID));
    const json metaJson = json::parse(
        QJsonDocument(raw.value(QStringLiteral("MetaData")).toObject()).toJson().toStdString());
    const PluginMetadata meta = PluginMetadata::fromJson(metaJson);
    QCOMPARE(QString::fromStdString(meta.id), id);
    QCOMPARE(meta.kind, std::string("basis"));
    QCOMPARE(meta.apiVersion, kPluginApiVersion);
    QVERIFY(!meta.description.empty());
    QVERIFY(!meta.parameters.empty());
    const ParameterSpec& degree = meta.parameters[0];
    QCOMPARE(degree.id, std::string("degree"));
    QCOMPARE(degree.type, ParameterType::Int);
    QCOMPARE(degree.defaultValue.get<int>(), 2);
    QCOMPARE(*degree.min, 1.0);
    QCOMPARE(*degree.max, double(maxDegree)); // the metadata says what create() enforces
    if (id == QLatin1String("gaussian")) {
        QCOMPARE(meta.parameters.size(), std::size_t(3));
        QCOMPARE(meta.parameters[1].id, std::string("sigma"));
        QCOMPARE(meta.parameters[1].defaultValue.get<double>(), 1.0);
        QCOMPARE(meta.parameters[2].id, std::string("seed"));
        QCOMPARE(meta.parameters[2].defaultValue.get<int>(), 0);
    }

    QObject* instance = loader.instance();
    QVERIFY2(instance, qPrintable(loader.errorString()));
    const auto* plugin = qobject_cast<BasisPlugin*>(instance);
    QVERIFY(plugin);
    QCOMPARE(plugin->containsLinearTerms(), linearTerms);
    const json params{{"degree", 2}};
    QCOMPARE(quint64(plugin->basisDimension(7, params)), dimensionP7);
    QCOMPARE(plugin->basisDimension(4, params),
             kwtest::core_bases::dimension(id.toStdString(), 4, params));
    const auto basis = plugin->create(4, params);
    QCOMPARE(QString::fromStdString(basis->id()), id);
    QCOMPARE(std::uint64_t(basis->size()), plugin->basisDimension(4, params));
    QCOMPARE(basis->containsLinearTerms(), linearTerms);
    const auto loaded = plugin->load(basis->toJson());
    QVERIFY(loaded->toJson() == basis->toJson());
    // Errors cross the plugin boundary as the core's typed exceptions.
    QVERIFY_THROWS_EXCEPTION(InputError, (void)plugin->create(4, json{{"degree", 0}}));
    QVERIFY_THROWS_EXCEPTION(InputError, (void)plugin->basisDimension(4, json::object()));
}

QTEST_GUILESS_MAIN(BasisPluginsTest)
#include "BasisPluginsTest.moc"
