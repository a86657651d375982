// The conformance vectors of METHOD.md: every case of tests/data/conformance/expected.json
// run through runFit with the build tree's plugins. Dimensions, samples and statuses must
// match exactly; NRMSE per set, per output, per run and h-step to 1e-6 relative (1e-2 where
// the case is "sensitive"; not at all where it is "chaotic", an interpolating fit whose free
// run amplifies rounding beyond any tolerance); Gaussian centers to 1e-12.
#include "PluginFixture.h"
#include "TestSupport.h"

#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/Score.h"

#include <QtTest>

#include <fstream>

using nlohmann::json;

namespace {

json expectedCases() {
    std::ifstream in(kwtest::conformanceDir() / "expected.json");
    return json::parse(in);
}

/// The request a case's `fit` command line stands for.
koopman::FitRequest requestFor(const json& c) {
    koopman::FitRequest r;
    r.config.model = c["model"].get<std::string>();
    r.config.basis = c["basis"].get<std::string>();
    r.config.delays = c["delays"].get<int>();
    r.config.basisParams = {{"degree", c["degree"].get<int>()}};
    const auto args = c["args"].get<std::vector<std::string>>();
    for (std::size_t i = 0; i + 1 < args.size(); i += 2) {
        const std::string& name = args[i];
        const std::string& value = args[i + 1];
        if (name == "--ridge")
            r.config.ridge = std::stod(value);
        else if (name == "--rollout")
            r.config.rollout = koopman::rolloutFromString(value);
        else if (name == "--horizon")
            r.horizon = std::stoi(value);
        else if (name == "--seed")
            r.config.seed = std::stoull(value);
        else if (name == "--sigma")
            r.config.basisParams["sigma"] = std::stod(value);
        else if (name == "--order")
            r.config.modelParams["order"] = std::stoi(value);
        else
            throw std::runtime_error("conformance case uses an argument this test does not map: " +
                                     name);
    }
    return r;
}

/// Every number under a key named `key` anywhere in `j`, flattened in order.
void collectNumbers(const json& j, std::vector<double>& out) {
    if (j.is_number())
        out.push_back(j.get<double>());
    else if (j.is_array())
        for (const json& e : j)
            collectNumbers(e, out);
}
bool findKey(const json& j, const std::string& key, json& found) {
    if (j.is_object()) {
        if (j.contains(key)) {
            found = j[key];
            return true;
        }
        for (const auto& [k, v] : j.items())
            if (findKey(v, key, found))
                return true;
    } else if (j.is_array()) {
        for (const json& e : j)
            if (findKey(e, key, found))
                return true;
    }
    return false;
}

} // namespace

class ConformanceTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kwtest::PluginFixture> plugins_;
    koopman::Session session_;
    double worstRelative_ = 0.0;
    QString worstWhere_;
    int checked_ = 0;
    QStringList mismatches_; ///< NRMSE outside the tolerance in the current case
    /// The current case is "chaotic": its free-run NRMSE is decided by rounding, not by the
    /// method (measured with an SVD of R and with the eigenvalues of R Rᵀ, both METHOD.md §6,
    /// whose W differ by 4e-7 relative, the train NRMSE is 2.79 and 2.60; the independent
    /// implementation itself gives 3.19 or 3.48 on two machines), so only its dimensions,
    /// samples and statuses are conformance numbers.
    bool chaotic_ = false;

    /// Compares one NRMSE (or null) and records the relative error.
    void compareNumber(const json& expected, const std::optional<double>& actual, double tol,
                       const QString& where) {
        if (chaotic_)
            return;
        if (expected.is_null()) {
            QVERIFY2(!actual.has_value(), qPrintable(where + QStringLiteral(": expected null")));
            return;
        }
        QVERIFY2(actual.has_value(), qPrintable(where + QStringLiteral(": got null")));
        const double e = expected.get<double>();
        const double rel = std::abs(*actual - e) / std::abs(e);
        ++checked_;
        if (rel > worstRelative_) {
            worstRelative_ = rel;
            worstWhere_ = where;
        }
        if (!kwtest::nearRelative(*actual, e, tol))
            mismatches_ << QStringLiteral("%1: %2, expected %3 (relative error %4, tol %5)")
                               .arg(where)
                               .arg(*actual, 0, 'g', 17)
                               .arg(e, 0, 'g', 17)
                               .arg(rel)
                               .arg(tol);
    }

    void compareScore(const json& expected, const koopman::PartSetScore& actual, double tol,
                      const QString& where) {
        QCOMPARE(QString::fromLatin1(koopman::toString(actual.status)),
                 QString::fromStdString(expected["status"].get<std::string>()));
        QCOMPARE(qint64(actual.samples), expected["samples"].get<qint64>());
        compareNumber(expected["nrmse"], actual.nrmse, tol, where + QStringLiteral(".nrmse"));
        if (expected["nrmse_per_output"].is_array()) {
            const json& per = expected["nrmse_per_output"];
            QCOMPARE(actual.perOutput.size(), per.size());
            for (std::size_t j = 0; j < per.size(); ++j)
                compareNumber(per[j], actual.perOutput[j], tol,
                              where + QStringLiteral(".nrmse_per_output[%1]").arg(j));
        }
        const json& runs = expected["per_run"];
        QCOMPARE(actual.perRun.size(), runs.size());
        for (std::size_t r = 0; r < runs.size(); ++r) {
            const koopman::RunScore& run = actual.perRun[r];
            const QString at = where + QStringLiteral(".per_run[%1]").arg(r);
            QCOMPARE(QString::fromStdString(run.name),
                     QString::fromStdString(runs[r]["name"].get<std::string>()));
            QCOMPARE(QString::fromLatin1(koopman::toString(run.status)),
                     QString::fromStdString(runs[r]["status"].get<std::string>()));
            QCOMPARE(qint64(run.samples), runs[r]["samples"].get<qint64>());
            compareNumber(runs[r]["nrmse"], run.nrmse, tol, at + QStringLiteral(".nrmse"));
            if (runs[r]["nrmse_per_output"].is_array())
                for (std::size_t j = 0; j < runs[r]["nrmse_per_output"].size(); ++j)
                    compareNumber(runs[r]["nrmse_per_output"][j], run.perOutput.at(j), tol,
                                  at + QStringLiteral(".nrmse_per_output[%1]").arg(j));
        }
    }

private slots:
    void initTestCase() {
        plugins_ = std::make_unique<kwtest::PluginFixture>();
        session_ = kwtest::conformanceSession();
    }

    void cleanupTestCase() {
        qInfo("conformance: %d numbers compared, worst relative error %.3g at %s", checked_,
              worstRelative_, qPrintable(worstWhere_));
    }

    void matchesTheIndependentImplementation_data() {
        QTest::addColumn<int>("index");
        const json cases = expectedCases()["results"];
        for (std::size_t i = 0; i < cases.size(); ++i) {
            const json& c = cases[i];
            std::string args;
            for (const json& a : c["args"])
                args += " " + a.get<std::string>();
            const std::string name = c["basis"].get<std::string>() + " " +
                                     c["model"].get<std::string>() + " p" +
                                     std::to_string(c["degree"].get<int>()) + " d" +
                                     std::to_string(c["delays"].get<int>()) + args;
            QTest::newRow(name.c_str()) << int(i);
        }
    }

    void matchesTheIndependentImplementation() {
        QFETCH(int, index);
        mismatches_.clear();
        const json c = expectedCases()["results"][std::size_t(index)];
        const std::string basis = c["basis"].get<std::string>();
        const std::string model = c["model"].get<std::string>();
        if (!plugins_->has(basis, model))
            QSKIP(
                qPrintable(QStringLiteral("plugins '%1'/'%2' are not built")
                               .arg(QString::fromStdString(basis), QString::fromStdString(model))));
        const double tol = c.value("sensitive", false) ? 1e-2 : 1e-6;
        chaotic_ = c.value("chaotic", false);

        const koopman::FitOutcome outcome =
            koopman::runFit(session_, requestFor(c), plugins_->lookup());
        QVERIFY2(outcome.status != koopman::FitStatus::Refused &&
                     outcome.status != koopman::FitStatus::Failed,
                 qPrintable(QString::fromStdString(outcome.reason)));

        QCOMPARE(qint64(outcome.dims.basisDim.value_or(0)), c["basis_dim"].get<qint64>());
        QCOMPARE(qint64(outcome.dims.liftedDim.value_or(0)), c["lifted_dim"].get<qint64>());
        QCOMPARE(qint64(outcome.dims.regressorDim), c["regressor_dim"].get<qint64>());

        compareScore(c["train"], outcome.train, tol, QStringLiteral("train"));
        compareScore(c["test"], outcome.test, tol, QStringLiteral("test"));
        if (c["train"].contains("h_step")) {
            QVERIFY(outcome.trainAhead && outcome.testAhead);
            QCOMPARE(outcome.trainAhead->horizon, c["train"]["h_step"]["horizon"].get<int>());
            compareScore(c["train"]["h_step"], *outcome.trainAhead, tol,
                         QStringLiteral("train.h_step"));
            compareScore(c["test"]["h_step"], *outcome.testAhead, tol,
                         QStringLiteral("test.h_step"));
        }
        const bool anyDiverged =
            c["train"]["status"] == "diverged" || c["test"]["status"] == "diverged";
        QCOMPARE(outcome.status,
                 anyDiverged ? koopman::FitStatus::Diverged : koopman::FitStatus::Ok);

        QVERIFY2(mismatches_.isEmpty(), qPrintable(mismatches_.join(QStringLiteral("\n"))));

        if (c.contains("centers")) {
            QVERIFY(outcome.model);
            json centers;
            QVERIFY2(findKey(outcome.model->toJson(), "centers", centers),
                     "the saved Gaussian basis has no 'centers'");
            std::vector<double> actual, expected;
            collectNumbers(centers, actual);
            collectNumbers(c["centers"], expected);
            QCOMPARE(actual.size(), expected.size());
            for (std::size_t i = 0; i < expected.size(); ++i)
                KW_EXPECT_NEAR(actual[i], expected[i], 1e-12);
            json sigma;
            QVERIFY(findKey(outcome.model->toJson(), "sigma", sigma));
            KW_EXPECT_NEAR(sigma.get<double>(), c["sigma"].get<double>(), 1e-15);
        }
    }
};

QTEST_GUILESS_MAIN(ConformanceTest)
#include "ConformanceTest.moc"
