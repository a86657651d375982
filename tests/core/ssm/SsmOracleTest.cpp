// The SSM against SLICOT (METHOD.md §6, docs/ssm.md "The SLICOT oracle"): for every session
// of tests/data/ssm-oracle and every order the oracle was run at, our test NRMSE is at most
// 1.10 x that of SLICOT's N4SID (Octave's control package, n4sid(dat, 's', 10, 'n', nx)) on
// the same scaled, mean-removed data. The committed numbers were made by
// tests/oracle/regenerate.sh; this test needs no Octave.
//
// It also checks the oracle's scoring: SLICOT's own A, B, C, D, loaded as a saved SSM with our
// fit's means, scored by our free run (initial state over the first L samples, rows d+1 … K−1)
// give the NRMSE the Octave script computed, so both sides are scored the same way.
#include "TestSupport.h"

#include "koopman/data/SessionIo.h"
#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/Score.h"
#include "koopman/models/MatrixJson.h"
#include "koopman/models/StateSpaceModel.h"
#include "koopman/prep/Scaling.h"
#include "registry/PluginRegistry.h"

#include <QObject>
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

using namespace koopman;
using nlohmann::json;

namespace {

std::filesystem::path oracleDir() {
    return kwtest::dataDir() / "ssm-oracle";
}

std::vector<std::filesystem::path> oracleFiles() {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(oracleDir()))
        if (entry.path().extension() == ".json")
            files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

json readJson(const std::filesystem::path& file) {
    std::ifstream in(file);
    return json::parse(in);
}

} // namespace

class SsmOracleTest : public QObject {
    Q_OBJECT

    kw::PluginRegistry registry_{{QStringLiteral(KW_PLUGIN_DIR)}};

private slots:
    void initTestCase() {
        registry_.load();
        if (!registry_.model("ssm"))
            QSKIP("the ssm plugin is not built");
        QVERIFY2(oracleFiles().size() >= 5, "tests/data/ssm-oracle holds fewer than 5 sessions");
    }

    void withinTenPercentOfSlicot_data() {
        QTest::addColumn<QString>("file");
        QTest::addColumn<int>("fit");
        for (const auto& file : oracleFiles()) {
            const json oracle = readJson(file);
            for (std::size_t i = 0; i < oracle["fits"].size(); ++i) {
                const std::string tag = file.stem().string() + " nx=" +
                                        std::to_string(oracle["fits"][i]["order"].get<int>());
                QTest::newRow(tag.c_str()) << QString::fromStdString(file.string()) << int(i);
            }
        }
    }

    void withinTenPercentOfSlicot() {
        QFETCH(QString, file);
        QFETCH(int, fit);
        const json oracle = readJson(file.toStdString());
        const json& reference = oracle["fits"][std::size_t(fit)];
        const Session session =
            loadSession(kwtest::dataDir() / oracle["session"].get<std::string>());
        QVERIFY(oracle["training_parts"].get<int>() >= 2);

        FitRequest request;
        request.config.model = "ssm";
        request.config.delays = oracle["delays"].get<int>();
        request.config.modelParams["order"] = reference["order"].get<int>();
        const FitOutcome ours = runFit(session, request, registry_.lookup());
        QVERIFY2(ours.status == FitStatus::Ok, ours.reason.c_str());
        QVERIFY(ours.test.nrmse);
        const double slicot = reference["test"]["nrmse"].get<double>();
        QCOMPARE(qint64(ours.test.samples), reference["test"]["samples"].get<qint64>());
        qInfo("%s: ours test NRMSE %.5f, SLICOT %.5f, ratio %.3f", QTest::currentDataTag(),
              *ours.test.nrmse, slicot, *ours.test.nrmse / slicot);
        QVERIFY2(*ours.test.nrmse <= 1.10 * slicot,
                 qPrintable(QStringLiteral("test NRMSE %1 > 1.10 x SLICOT's %2")
                                .arg(*ours.test.nrmse)
                                .arg(slicot)));

        // SLICOT's matrices through our scorer: the oracle scored them as we score ours.
        const auto* fitted = dynamic_cast<const StateSpaceModel*>(ours.model.get());
        QVERIFY(fitted);
        json saved = {{"model", "ssm"},
                      {"delays", request.config.delays},
                      {"A", reference["A"]},
                      {"B", reference["B"]},
                      {"C", reference["C"]},
                      {"D", reference["D"]},
                      {"input_mean", matrixToJson(fitted->inputMean())},
                      {"output_mean", matrixToJson(fitted->outputMean())}};
        const StateSpaceModel theirs = StateSpaceModel::fromJson(saved);
        std::vector<Part> test;
        for (const Part& part : partsOf(session, PartRole::Test))
            test.push_back(ours.scaling.scalePart(part));
        const PartSetScore rescored = scoreFreeRun(theirs, test);
        QVERIFY(rescored.nrmse);
        QVERIFY2(std::abs(*rescored.nrmse - slicot) <= 1e-6 * slicot,
                 qPrintable(QStringLiteral("SLICOT's model scored here: %1, by the oracle: %2")
                                .arg(*rescored.nrmse, 0, 'g', 12)
                                .arg(slicot, 0, 'g', 12)));
    }
};

QTEST_GUILESS_MAIN(SsmOracleTest)
#include "SsmOracleTest.moc"
