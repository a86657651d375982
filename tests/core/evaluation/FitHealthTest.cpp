// The numerical health of a fit (FitHealth.h, docs/health.md): spectral radii against closed
// forms (a diagonal matrix, a rotation, a first-order plant fitted by each model), the test
// range per channel, the warnings of issue 11's meaningless `ok` fits (an interpolating fit,
// an NRMSE above 1, a 1e308 sample), a refused fit's null, and the JSON read back.
#include "PluginFixture.h"
#include "TestSupport.h"

#include "koopman/evaluation/FitHealth.h"
#include "koopman/evaluation/FitRunner.h"

#include <QtTest>

#include <cmath>

using koopman::FitStatus;
using koopman::Index;
using koopman::Matrix;

namespace {

/// y_{k+1} = a·y_k + 0.5·u_k with a square-wave-like input: one output "angle", one input
/// "duty", a training run of `trainRows` samples and a test run of 60.
koopman::Session firstOrderSession(double a, Index trainRows) {
    koopman::Session s;
    s.name = "first-order";
    s.samplePeriod = 0.1;
    s.inputs = {{"duty", "1"}};
    s.outputs = {{"angle", "deg"}};
    const auto run = [&](const std::string& name, koopman::RunRole role, Index rows, int phase) {
        koopman::Run r;
        r.name = name;
        r.file = "runs/" + name + ".csv";
        r.role = role;
        r.t = koopman::Vector::LinSpaced(rows, 0.0, 0.1 * double(rows - 1));
        r.u.resize(rows, 1);
        r.y.resize(rows, 1);
        r.aux.resize(rows, 0);
        double y = 0.2;
        for (Index k = 0; k < rows; ++k) {
            r.u(k, 0) = std::sin(0.7 * double(k + phase)) + 0.5 * std::cos(1.9 * double(k));
            r.y(k, 0) = y;
            y = a * y + 0.5 * r.u(k, 0);
        }
        return r;
    };
    s.runs.push_back(run("train", koopman::RunRole::Train, trainRows, 0));
    s.runs.push_back(run("test", koopman::RunRole::Test, 60, 3));
    return s;
}

koopman::FitRequest request(const std::string& basis, const std::string& model, int degree,
                            int delays) {
    koopman::FitRequest r;
    r.config.basis = basis;
    r.config.model = model;
    r.config.delays = delays;
    if (!basis.empty())
        r.config.basisParams = {{"degree", degree}};
    return r;
}

bool hasWarning(const koopman::FitOutcome& o, const std::string& words) {
    if (!o.health)
        return false;
    for (const std::string& w : o.health->warnings)
        if (w.find(words) != std::string::npos)
            return true;
    return false;
}

QByteArray warningsOf(const koopman::FitOutcome& o) {
    std::string all;
    if (o.health)
        for (const std::string& w : o.health->warnings)
            all += w + " | ";
    return QByteArray::fromStdString(all);
}

} // namespace

class FitHealthTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kwtest::PluginFixture> plugins_;

    void requirePlugins(const std::string& basis, const std::string& model) {
        if (!plugins_->has(basis, model))
            QSKIP("the basis/model plugins are not built");
    }

private slots:
    void initTestCase() { plugins_ = std::make_unique<kwtest::PluginFixture>(); }

    void spectralRadiusOfClosedForms() {
        const Matrix diagonal =
            koopman::Vector(koopman::Vector::Map(std::vector<double>{0.5, -1.2, 0.9}.data(), 3))
                .asDiagonal();
        auto s = koopman::stabilityOf(diagonal, "D");
        KW_EXPECT_NEAR(*s.spectralRadius, 1.2, 1e-14);
        QCOMPARE(s.modesOutside, Index(1));

        // 1.1 · rotation by 0.3 rad beside 0.4: a complex pair of modulus 1.1.
        Matrix rotation = Matrix::Zero(3, 3);
        rotation << 1.1 * std::cos(0.3), -1.1 * std::sin(0.3), 0, 1.1 * std::sin(0.3),
            1.1 * std::cos(0.3), 0, 0, 0, 0.4;
        s = koopman::stabilityOf(rotation, "R");
        KW_EXPECT_NEAR(*s.spectralRadius, 1.1, 1e-13);
        QCOMPARE(s.modesOutside, Index(2));

        s = koopman::stabilityOf(Matrix::Identity(2, 2), "I"); // on the circle: not outside
        QCOMPARE(s.modesOutside, Index(0));
        s = koopman::stabilityOf(Matrix::Identity(koopman::kStabilityMaxDimension + 1,
                                                  koopman::kStabilityMaxDimension + 1),
                                 "big");
        QVERIFY(!s.spectralRadius);
        QVERIFY(s.note.find("not computed") != std::string::npos);
    }

    // y_{k+1} = 0.8 y_k + 0.5 u_k is in every model's class: each reports radius 0.8 (the KLM
    // without its constant's mode, the KNM's Jacobian, the SSM's A), rank = columns, no warning.
    void aFirstOrderPlantHasItsPole_data() {
        QTest::addColumn<QString>("basis");
        QTest::addColumn<QString>("model");
        QTest::newRow("linear") << "monomial"
                                << "linear";
        QTest::newRow("bilinear") << "monomial"
                                  << "bilinear";
        QTest::newRow("nonlinear") << "monomial"
                                   << "nonlinear";
        QTest::newRow("ssm") << ""
                             << "ssm";
    }
    void aFirstOrderPlantHasItsPole() {
        QFETCH(QString, basis);
        QFETCH(QString, model);
        requirePlugins(basis.toStdString(), model.toStdString());
        const auto session = firstOrderSession(0.8, 200);
        auto r = request(basis.toStdString(), model.toStdString(), 1, 0);
        if (model == "ssm")
            r.config.modelParams = {{"order", 1}};
        const auto o = koopman::runFit(session, r, plugins_->lookup());
        QCOMPARE(o.status, FitStatus::Ok);
        QVERIFY(o.health);
        QVERIFY(o.health->stability);
        KW_EXPECT_NEAR(*o.health->stability->spectralRadius, 0.8, 1e-6);
        QCOMPARE(o.health->stability->modesOutside, Index(0));
        if (model != "ssm") {
            QVERIFY(o.health->regression);
            const auto& reg = *o.health->regression;
            QCOMPARE(reg.columns, Index(o.dims.regressorDim));
            QCOMPARE(reg.pairs, Index(199)); // k = 0 … 198 of 200 samples (d = 0)
            QCOMPARE(reg.rank, reg.columns);
            QCOMPARE(reg.collinearCount, Index(0));
            QCOMPARE(reg.constantCount, Index(0));
        } else {
            QVERIFY(!o.health->regression);
        }
        QVERIFY2(o.health->warnings.empty(), warningsOf(o).constData());
    }

    void anUnstablePlantIsUnstable() {
        requirePlugins("monomial", "linear");
        const auto o = koopman::runFit(firstOrderSession(1.05, 60),
                                       request("monomial", "linear", 1, 0), plugins_->lookup());
        QVERIFY(o.health && o.health->stability);
        KW_EXPECT_NEAR(*o.health->stability->spectralRadius, 1.05, 1e-6);
        QCOMPARE(o.health->stability->modesOutside, Index(1));
        QVERIFY2(hasWarning(o, "unstable model: spectral radius 1.05"), warningsOf(o).constData());
    }

    // Issue 11: 10 snapshot pairs for 210 regressors (KNM, monomial ρ = 6, p = 4:
    // C(10, 6) = 210) is `ok` with a training NRMSE of ~0 — it interpolates.
    void tenPairsForTwoHundredTenRegressorsInterpolate() {
        requirePlugins("monomial", "nonlinear");
        const auto o = koopman::runFit(firstOrderSession(0.8, 12),
                                       request("monomial", "nonlinear", 6, 1), plugins_->lookup());
        QVERIFY(o.status == FitStatus::Ok || o.status == FitStatus::Diverged);
        QVERIFY(o.health && o.health->regression);
        QCOMPARE(o.health->regression->pairs, Index(10));
        QCOMPARE(o.health->regression->columns, Index(210));
        QVERIFY(o.health->regression->rank <= 10);
        QCOMPARE(o.health->regression->form, std::string("kernel"));
        QVERIFY2(hasWarning(o, "interpolating fit: 10 snapshot pairs for 210 regressor columns"),
                 warningsOf(o).constData());
        QVERIFY2(hasWarning(o, "rank-deficient fit"), warningsOf(o).constData());
        QVERIFY(!o.health->regression->collinearFirst.empty());
    }

    // Issue 11: the Fourier KNM at ρ = 4 on the demo session is `ok` with a test NRMSE near 16.
    void aFourierKnmOnTheDemoSessionIsWorseThanTheMean() {
        requirePlugins("fourier", "nonlinear");
        const auto demo = kwtest::dataDir() / ".." / ".." / "resources" / "demo-session";
        if (!std::filesystem::exists(demo / "session.json"))
            QSKIP("resources/demo-session is not in the tree");
        const auto session = koopman::loadSession(demo);
        const auto o =
            koopman::runFit(session, request("fourier", "nonlinear", 4, 1), plugins_->lookup());
        QVERIFY(o.test.nrmse);
        QVERIFY2(*o.test.nrmse > 1.0, qPrintable(QString::number(*o.test.nrmse)));
        QVERIFY2(hasWarning(o, "test NRMSE"), warningsOf(o).constData());
        QVERIFY2(hasWarning(o, "worse than a constant at the mean"), warningsOf(o).constData());
    }

    // Issue 11: one 1e308 sample among normal outputs. In the test data it is far outside the
    // training range; in the training data it squeezes every other sample onto -1.
    void aHugeTestSampleIsOutsideTheTrainingRange() {
        requirePlugins("monomial", "linear");
        auto session = firstOrderSession(0.8, 200);
        session.runs[1].y(30, 0) = 1e308;
        const auto o =
            koopman::runFit(session, request("monomial", "linear", 2, 1), plugins_->lookup());
        QVERIFY(o.health);
        const auto& range = o.health->testRange;
        QCOMPARE(range.size(), std::size_t(2));
        QCOMPARE(range[0].channel, std::string("angle"));
        KW_EXPECT_NEAR(range[0].fractionOutside, 1.0 / 60.0, 1e-12);
        QVERIFY(range[0].maxAbsScaled > 1e300);
        QCOMPARE(range[1].role, std::string("input"));
        QCOMPARE(range[1].fractionOutside, 0.0);
        QVERIFY2(hasWarning(o, "test data outside the training range [-1, 1]: output 'angle'"),
                 warningsOf(o).constData());
        for (const std::string& w : o.health->warnings)
            QVERIFY2(w.find("nan") == std::string::npos, w.c_str());
    }

    void aHugeTrainingSampleLeavesAWarning() {
        requirePlugins("monomial", "linear");
        auto session = firstOrderSession(0.8, 200);
        session.runs[0].y(30, 0) = 1e308;
        const auto o =
            koopman::runFit(session, request("monomial", "linear", 2, 1), plugins_->lookup());
        QVERIFY(o.health);
        // Every other sample of 'angle' is squeezed onto -1: its columns are constant.
        QVERIFY2(hasWarning(o, "rank-deficient fit"), warningsOf(o).constData());
        QVERIFY2(hasWarning(o, "constant: angle[k-1]") || hasWarning(o, "constant: column"),
                 warningsOf(o).constData());
    }

    void aRefusedFitHasNoHealth() {
        requirePlugins("monomial", "linear");
        auto r = request("monomial", "linear", 2, 1);
        r.maxMemoryBytes = 10.0;
        const auto o = koopman::runFit(firstOrderSession(0.8, 100), r, plugins_->lookup());
        QCOMPARE(o.status, FitStatus::Refused);
        QVERIFY(!o.health);
        const auto j = o.toJson();
        QVERIFY(j.contains("health"));
        QVERIFY(j["health"].is_null());
    }

    void anSsmHasNoRegressionFigures() {
        requirePlugins("", "ssm");
        auto r = request("", "ssm", 0, 1);
        r.config.modelParams = {{"order", 1}};
        const auto o = koopman::runFit(firstOrderSession(0.8, 100), r, plugins_->lookup());
        const nlohmann::json j = o.toJson()["health"];
        QVERIFY(j["rank"].is_null());
        QVERIFY(j["gram_condition"].is_null());
        QVERIFY(j["spectral_radius"].is_number());
        QCOMPARE(j["state_matrix"].get<std::string>(), std::string("A"));
    }

    void theJsonReadsBack() {
        requirePlugins("monomial", "nonlinear");
        const auto o = koopman::runFit(firstOrderSession(0.8, 12),
                                       request("monomial", "nonlinear", 6, 1), plugins_->lookup());
        QVERIFY(o.health);
        const nlohmann::json j = o.toJson()["health"];
        // CONTRACT.md's names, then the detail (docs/health.md).
        for (const char* key : {"rank", "columns", "gram_condition", "spectral_radius",
                                "unstable_modes", "test_outside_range", "warnings"})
            QVERIFY2(j.contains(key), key);
        QCOMPARE(j["columns"].get<int>(), 210);
        QCOMPARE(j["pairs"].get<int>(), 10);
        QVERIFY(j["collinear_columns"]["first"].is_array());
        QVERIFY(j["spectral_radius"].is_number());
        QCOMPARE(j["test_outside_range"].size(), std::size_t(2));
        QCOMPARE(koopman::FitHealth::fromJson(j).toJson(), j);
    }
};

QTEST_GUILESS_MAIN(FitHealthTest)
#include "FitHealthTest.moc"
