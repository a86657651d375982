// Progress from the engine: a fit run under a listener reports its stages in the order runFit
// runs them and the Gram's rows up to all of them; a listener on one thread hears nothing of
// a fit on another; a listener that throws never stops the fit.
#include "PluginFixture.h"

#include "koopman/evaluation/FitRunner.h"
#include "koopman/models/FitProgress.h"

#include <QtTest>

#include <memory>
#include <thread>
#include <vector>

namespace {

struct Report {
    std::string stage;
    double done;
    double total;
};

koopman::FitRequest klm() {
    koopman::FitRequest r;
    r.config.model = "linear";
    r.config.basis = "monomial";
    r.config.basisParams = {{"degree", 2}};
    return r;
}

} // namespace

class FitProgressTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kwtest::PluginFixture> plugins_;
    koopman::Session session_;

private slots:
    void initTestCase() {
        plugins_ = std::make_unique<kwtest::PluginFixture>();
        if (!plugins_->has("monomial", "linear"))
            QSKIP("the plugins are not built");
        session_ = kwtest::conformanceSession();
    }

    void stagesInOrderAndRowsUpToAll() {
        std::vector<Report> reports;
        koopman::FitRequest r = klm();
        r.validationFraction = 0.2;
        {
            const koopman::ScopedFitProgress listen(
                [&](const std::string& stage, double done, double total) {
                    reports.push_back({stage, done, total});
                });
            const koopman::FitOutcome o = koopman::runFit(session_, r, plugins_->lookup());
            QCOMPARE(o.status, koopman::FitStatus::Ok);
        }
        std::vector<std::string> stages;
        for (const Report& rep : reports)
            if (stages.empty() || stages.back() != rep.stage)
                stages.push_back(rep.stage);
        QCOMPARE(stages, (std::vector<std::string>{"fit", "solving", "scoring", "validation fit",
                                                   "solving", "validation scoring"}));
        // Within the fit stage the rows only grow, and the last report is all of them.
        double last = -1.0;
        Report final{};
        for (const Report& rep : reports) {
            if (rep.stage != "fit" || rep.total == 1.0)
                continue;
            QVERIFY(rep.done > last);
            QVERIFY(rep.done <= rep.total);
            last = rep.done;
            final = rep;
        }
        QVERIFY(final.total > 1.0);
        QCOMPARE(final.done, final.total);
    }

    void noListenerOnThisThreadHearsNothing() {
        std::vector<Report> reports;
        const koopman::ScopedFitProgress listen(
            [&](const std::string& stage, double done, double total) {
                reports.push_back({stage, done, total});
            });
        koopman::FitStatus status = koopman::FitStatus::Failed;
        std::thread other(
            [&] { status = koopman::runFit(session_, klm(), plugins_->lookup()).status; });
        other.join();
        QCOMPARE(status, koopman::FitStatus::Ok);
        QVERIFY(reports.empty());
    }

    void aThrowingListenerDoesNotStopTheFit() {
        int calls = 0;
        const koopman::ScopedFitProgress listen([&](const std::string&, double, double) {
            ++calls;
            throw std::runtime_error("a listener that fails");
        });
        QCOMPARE(koopman::runFit(session_, klm(), plugins_->lookup()).status,
                 koopman::FitStatus::Ok);
        QCOMPARE(calls, 1); // heard once, then dropped
    }
};

QTEST_GUILESS_MAIN(FitProgressTest)
#include "FitProgressTest.moc"
