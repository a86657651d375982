// Algorithm 1 (METHOD.md §8) on the conformance session with the real plugins: one result
// per cell, exactly one best degree per (basis, model, delays) chosen on the validation
// hold-out, cell numbers equal to runFit's (and to the conformance vectors), refusals that do
// not stop the sweep, and results independent of the number of jobs.
#include "TestSupport.h"

#include "koopman/Error.h"
#include "koopman/data/SessionIo.h"
#include "koopman/evaluation/FitGuard.h"
#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/ParallelFor.h"
#include "koopman/evaluation/Sweep.h"
#include "koopman/models/BlasThreads.h"
#include "registry/PluginRegistry.h"

#include <QtTest>

#include <thread>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <tuple>

using koopman::FitStatus;
using koopman::SweepCell;
using koopman::SweepRequest;
using koopman::SweepResult;

namespace {

SweepRequest smallRequest() {
    SweepRequest r;
    r.bases = {"monomial", "hermite"};
    r.models = {"linear", "nonlinear"};
    r.degreeFrom = 1;
    r.degreeTo = 2;
    r.ssmBaseline = true;
    r.jobs = 2;
    return r;
}

/// A cell's JSON without what depends on the clock or on how many cells shared the cores
/// (the measured time, and the cell's share of the machine's rate with the seconds at it).
nlohmann::json withoutTimes(nlohmann::json j) {
    j.erase("fit_seconds");
    if (j.contains("estimate")) {
        j["estimate"].erase("seconds");
        j["estimate"].erase("flops_per_second");
    }
    return j;
}

} // namespace

class SweepTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;
    koopman::PluginLookup lookup_;
    koopman::Session session_;
    SweepResult small_; // smallRequest(), run once and shared by the read-only checks

    SweepResult run(const SweepRequest& r) { return koopman::runSweep(session_, r, lookup_); }

private slots:
    void initTestCase() {
        registry_ = std::make_unique<kw::PluginRegistry>(QStringList{QStringLiteral(KW_PLUGIN_DIR)});
        registry_->load();
        for (const char* id : {"monomial", "hermite"})
            if (!registry_->basis(id))
                QSKIP("the basis plugins are not built");
        for (const char* id : {"linear", "nonlinear", "ssm"})
            if (!registry_->model(id))
                QSKIP("the model plugins are not built");
        lookup_ = registry_->lookup();
        session_ = koopman::loadSession(kwtest::dataDir() / "conformance" / "pendulum-session");
        small_ = run(smallRequest());
    }

    void oneResultPerCell() {
        // 2 bases x 2 models x 2 degrees + one SSM for the one delay count.
        QCOMPARE(small_.cells.size(), std::size_t(9));
        const auto json = small_.toJson();
        QCOMPARE(json["results"].size(), std::size_t(9));
        QCOMPARE(json["baseline"].size(), std::size_t(1));
        const auto& ssm = json["results"].back();
        QCOMPARE(ssm["model"].get<std::string>(), std::string("ssm"));
        QVERIFY(ssm["basis"].is_null());
        std::set<std::tuple<std::string, std::string, int>> seen;
        for (const auto& r : json["results"]) {
            QVERIFY(r.contains("best") && r["best"].is_boolean());
            QVERIFY(r.contains("validation"));
            const std::string basis = r["basis"].is_null() ? "" : r["basis"].get<std::string>();
            const int degree = r["degree"].is_null() ? 0 : r["degree"].get<int>();
            QVERIFY(seen.insert({basis, r["model"].get<std::string>(), degree}).second);
        }
    }

    void bestIsTheLowestValidationNrmseOfItsGroup() {
        std::map<std::tuple<std::string, std::string, int>, std::vector<const SweepCell*>> groups;
        for (const auto& c : small_.cells)
            if (!c.baseline)
                groups[{c.basis, c.model, c.delays}].push_back(&c);
        QCOMPARE(groups.size(), std::size_t(4));
        for (const auto& [key, cells] : groups) {
            int bests = 0;
            const SweepCell* best = nullptr;
            bool anyValidated = false;
            for (const SweepCell* c : cells) {
                anyValidated = anyValidated || c->validationNrmse().has_value();
                if (c->best) {
                    ++bests;
                    best = c;
                }
            }
            QCOMPARE(bests, anyValidated ? 1 : 0);
            if (!best)
                continue;
            QVERIFY(best->validationNrmse().has_value());
            for (const SweepCell* c : cells)
                if (c->validationNrmse())
                    QVERIFY(*best->validationNrmse() <= *c->validationNrmse());
            QCOMPARE(small_.bestOf(best->basis, best->model, best->delays), best);
            // The validation score is a real hold-out: fewer samples than the training set.
            QVERIFY(best->outcome.validation->samples < best->outcome.train.samples);
        }
    }

    void ridgesAreOneMoreGridDimension() {
        SweepRequest r;
        r.bases = {"monomial"};
        r.models = {"bilinear"};
        r.degreeFrom = 1;
        r.degreeTo = 2;
        r.ridges = {0.0, 1e-4, 1e-1, 10.0};
        r.ssmBaseline = true;
        const SweepResult result = run(r);
        QCOMPARE(result.cells.size(), std::size_t(2 * 4 + 1));
        QCOMPARE(QString::fromStdString(result.cells[1].label()),
                 QStringLiteral("monomial/bilinear degree=1 λ=0.0001 d=1"));
        QCOMPARE(result.toJson()["request"]["ridges"].size(), std::size_t(4));
        // The cells of one degree and its four λ stream one Gram per fit part (the refit,
        // the hold-out fit): 2 degrees x 2 parts x 3 fits that took it.
        QCOMPARE(result.gramsShared, 2 * 2 * 3);
        // Each cell is the fit of its own λ, validation included: the same bits as the fit
        // alone, which streams its own Gram.
        const SweepCell* best = nullptr;
        for (const auto& c : result.cells) {
            if (c.baseline)
                continue;
            QCOMPARE(c.outcome.config.ridge, c.ridge);
            koopman::FitRequest fit;
            fit.config.model = c.model;
            fit.config.basis = c.basis;
            fit.config.basisParams = {{"degree", c.degree}};
            fit.config.ridge = c.ridge;
            fit.validationFraction = r.validationFraction;
            const auto alone = koopman::runFit(session_, fit, lookup_);
            SweepCell twin = c;
            twin.outcome = alone;
            QCOMPARE(withoutTimes(result.cellJson(c)).dump(),
                     withoutTimes(result.cellJson(twin)).dump());
            QCOMPARE(c.validationNrmse().has_value(),
                     alone.validation && alone.validation->status == FitStatus::Ok &&
                         alone.validation->nrmse.has_value());
            if (c.validationNrmse())
                KW_EXPECT_NEAR(*c.validationNrmse(), *alone.validation->nrmse, 1e-12);
            if (c.best) {
                QVERIFY(!best); // one best (ρ, λ) per basis and model
                best = &c;
            }
        }
        // The hold-out's pick is the smallest validation NRMSE over every (ρ, λ).
        QVERIFY(best);
        for (const auto& c : result.cells)
            if (!c.baseline && c.validationNrmse())
                QVERIFY(*best->validationNrmse() <= *c.validationNrmse());
        // A larger λ shrinks the weights: the most regularized fit differs from the min-norm one.
        QVERIFY(result.cells[0].outcome.test.nrmse != result.cells[3].outcome.test.nrmse);
    }

    void cellNumbersEqualFit() {
        for (const auto& c : small_.cells) {
            koopman::FitRequest fit;
            fit.config.model = c.model;
            fit.config.delays = c.delays;
            if (!c.baseline) {
                fit.config.basis = c.basis;
                fit.config.basisParams = {{"degree", c.degree}};
            }
            const auto alone = koopman::runFit(session_, fit, lookup_);
            QCOMPARE(std::string(toString(c.outcome.status)), std::string(toString(alone.status)));
            QCOMPARE(c.outcome.train.samples, alone.train.samples);
            QCOMPARE(c.outcome.test.samples, alone.test.samples);
            QCOMPARE(c.outcome.train.nrmse.has_value(), alone.train.nrmse.has_value());
            if (alone.train.nrmse)
                KW_EXPECT_NEAR(*c.outcome.train.nrmse, *alone.train.nrmse, 1e-12);
            if (alone.test.nrmse)
                KW_EXPECT_NEAR(*c.outcome.test.nrmse, *alone.test.nrmse, 1e-12);
        }
    }

    void cellNumbersMatchTheConformanceVectors() {
        // expected.json: monomial/linear and hermite/nonlinear at ρ = 2, d = 1.
        const SweepCell* klm = nullptr;
        const SweepCell* knm = nullptr;
        for (const auto& c : small_.cells) {
            if (c.basis == "monomial" && c.model == "linear" && c.degree == 2)
                klm = &c;
            if (c.basis == "hermite" && c.model == "nonlinear" && c.degree == 2)
                knm = &c;
        }
        QVERIFY(klm && knm);
        QCOMPARE(*klm->outcome.dims.basisDim, std::uint64_t(14));
        QCOMPARE(*klm->outcome.dims.liftedDim, std::uint64_t(15));
        QCOMPARE(klm->outcome.train.samples, koopman::Index(998));
        QCOMPARE(klm->outcome.test.samples, koopman::Index(994));
        QVERIFY(std::abs(*klm->outcome.train.nrmse - 0.0903349753057128) <= 1e-6 * 0.0903349753057128);
        QVERIFY(std::abs(*klm->outcome.test.nrmse - 0.08145403214502378) <= 1e-6 * 0.08145403214502378);
        QVERIFY(std::abs(*knm->outcome.train.nrmse - 0.09808773590290885) <= 1e-6 * 0.09808773590290885);
        QVERIFY(std::abs(*knm->outcome.test.nrmse - 0.10420996286172392) <= 1e-6 * 0.10420996286172392);
    }

    void improvementIsRelativeToTheSsm() {
        const SweepCell* ssm = small_.baselineFor(1);
        QVERIFY(ssm && ssm->outcome.train.nrmse && ssm->outcome.test.nrmse);
        for (const auto& c : small_.cells) {
            if (c.baseline)
                continue;
            const auto imp = small_.improvementOf(c);
            QCOMPARE(imp.train.has_value(), c.outcome.train.nrmse.has_value());
            if (!imp.train)
                continue;
            const double s = *ssm->outcome.train.nrmse;
            KW_EXPECT_NEAR(*imp.train, (s - *c.outcome.train.nrmse) / s, 1e-15);
            const auto j = small_.cellJson(c);
            KW_EXPECT_NEAR(j["improvement_over_ssm"]["train"].get<double>(), *imp.train, 1e-15);
        }
    }

    void refusedCellDoesNotStopTheSweep() {
        SweepRequest r;
        r.bases = {"monomial"};
        r.models = {"nonlinear"};
        r.degreeFrom = 1;
        r.degreeTo = 4;
        r.jobs = 2;
        const SweepResult free = run(r);
        QCOMPARE(free.cells.size(), std::size_t(4));
        const double low = free.cells.front().outcome.estimate.bytes;
        const double high = free.cells.back().outcome.estimate.bytes;
        QVERIFY(low > 0.0 && high > 2.0 * low);
        r.maxMemoryBytes = std::sqrt(low * high); // room for ρ = 1, not for ρ = 4
        const SweepResult capped = run(r);
        QCOMPARE(capped.cells.size(), std::size_t(4));
        const SweepCell& refused = capped.cells.back();
        QCOMPARE(refused.degree, 4);
        QCOMPARE(std::string(toString(refused.outcome.status)), std::string("refused"));
        QVERIFY(!refused.outcome.reason.empty());
        QVERIFY(!refused.best);
        const auto j = capped.cellJson(refused);
        QCOMPARE(j["status"].get<std::string>(), std::string("refused"));
        QVERIFY(j["train"]["nrmse"].is_null());
        QCOMPARE(j["validation"]["status"].get<std::string>(), std::string("refused"));
        const SweepCell& first = capped.cells.front();
        QVERIFY(first.outcome.status != FitStatus::Refused);
        QVERIFY(first.outcome.train.nrmse.has_value());
        KW_EXPECT_NEAR(*first.outcome.train.nrmse, *free.cells.front().outcome.train.nrmse, 1e-12);
    }

    void jobsOneAndTwoGiveIdenticalResults() {
        SweepRequest r = smallRequest();
        r.jobs = 1;
        const SweepResult serial = run(r);
        QCOMPARE(serial.cells.size(), small_.cells.size());
        for (std::size_t i = 0; i < serial.cells.size(); ++i)
            QCOMPARE(QString::fromStdString(withoutTimes(serial.cellJson(serial.cells[i])).dump()),
                     QString::fromStdString(withoutTimes(small_.cellJson(small_.cells[i])).dump()));
    }

    void eachCellIsEstimatedAtItsShareOfTheRate() {
        const int cores = std::max(1u, std::thread::hardware_concurrency());
        for (const int jobs : {1, 2}) {
            SweepRequest r = smallRequest();
            r.jobs = jobs;
            r.rate = {8e9, "measured"};
            const SweepResult result = run(r);
            const int workers = std::min<int>(jobs, int(result.cells.size()));
            const double share =
                double(std::min(koopman::blasThreads(), koopman::blasThreadsPerCell(cores, workers))) /
                double(cores);
            for (const auto& cell : result.cells) {
                QCOMPARE(cell.outcome.rate.flopsPerSecond, 8e9 * share);
                QCOMPARE(cell.outcome.toJson()["estimate"]["seconds"].get<double>(),
                         cell.outcome.estimate.flops / (8e9 * share));
            }
        }
    }

    void progressCountsEveryCell() {
        SweepRequest r;
        r.bases = {"monomial"};
        r.models = {"linear"};
        r.degreeFrom = 1;
        r.degreeTo = 3;
        r.ssmBaseline = true;
        r.jobs = 2;
        std::vector<int> done;
        int total = -1;
        std::vector<std::string> labels;
        const auto result = koopman::runSweep(session_, r, lookup_,
                                              [&](int d, int t, const std::string& label) {
                                                  done.push_back(d);
                                                  total = t;
                                                  labels.push_back(label);
                                              });
        QCOMPARE(total, 4);
        QCOMPARE(done, (std::vector<int>{1, 2, 3, 4}));
        QCOMPARE(result.cells.size(), std::size_t(4));
        QVERIFY(std::count(labels.begin(), labels.end(), "ssm d=1") == 1);
    }

    // The status of a running sweep: every cell starts (named among the running ones) and
    // finishes once, and the work done is the sum of planSweep's estimates of the finished
    // cells, ending at the total.
    void statusNamesRunningCellsAndCountsEstimatedWork() {
        SweepRequest r = smallRequest();
        r.jobs = 2;
        const std::vector<koopman::PlannedCell> planned = koopman::planSweep(session_, r, lookup_);
        std::map<std::string, double> work;
        double total = 0.0;
        for (const koopman::PlannedCell& p : planned) {
            const double w = p.refusal.empty() ? p.work : 0.0;
            work[p.cell.label()] = w;
            total += w;
        }
        QVERIFY(total > 0.0);
        std::vector<koopman::SweepStatus> seen;
        const SweepResult result = koopman::runSweepWithStatus(
            session_, r, lookup_, [&](const koopman::SweepStatus& s) { seen.push_back(s); });
        // A start for each fit (a cell's refit and hold-out fit are two tasks, a refused cell
        // one), a finish for each cell.
        std::size_t fits = 0;
        for (const koopman::PlannedCell& p : planned)
            fits += p.refusal.empty() ? 2 : 1;
        QCOMPARE(seen.size(), fits + result.cells.size());
        QCOMPARE(planned.size(), result.cells.size());
        std::set<std::string> started;
        double done = 0.0;
        for (const koopman::SweepStatus& s : seen) {
            QCOMPARE(s.total, int(planned.size()));
            QVERIFY(std::abs(s.totalWork - total) <= 1e-9 * total);
            QVERIFY(s.running.size() <= 2);
            if (s.finished.empty()) {
                QVERIFY(started.insert(s.running.back()).second); // started once
            } else {
                QVERIFY(started.count(s.finished) == 1);
                QVERIFY(std::find(s.running.begin(), s.running.end(), s.finished) ==
                        s.running.end());
                done += work.at(s.finished);
                QVERIFY(std::abs(s.doneWork - done) <= 1e-9 * total);
            }
        }
        QCOMPARE(seen.back().done, int(planned.size()));
        QVERIFY(seen.back().running.empty());
        QVERIFY(std::abs(seen.back().fraction() - 1.0) < 1e-12);
    }

    // Parallel cells share the cores with the BLAS: inside the sweep every cell sees
    // ⌊cores / workers⌋ BLAS threads, and the count a lone fit uses comes back afterwards.
    void parallelCellsShareTheCoresWithTheBlas() {
        SweepRequest r;
        r.bases = {"monomial"};
        r.models = {"linear"};
        r.degreeFrom = 1;
        r.degreeTo = 3;
        r.jobs = 2;
        const int before = koopman::blasThreads();
        std::vector<int> seen;
        (void)koopman::runSweep(session_, r, lookup_, [&](int, int, const std::string&) {
            seen.push_back(koopman::blasThreads());
        });
        const int expected =
            std::min(before, koopman::blasThreadsPerCell(koopman::workerCount(0), 2));
        QCOMPARE(seen, std::vector<int>(3, expected));
        QVERIFY(2 * expected <= std::max(2, koopman::workerCount(0)));
        QCOMPARE(koopman::blasThreads(), before);
    }

    void cellsStartLargestFirst() {
        // One worker: cells finish in the order they start. Each cell's work as the guard
        // estimates it must not grow along that order, and the documented result order stays.
        SweepRequest r = smallRequest();
        r.jobs = 1;
        std::vector<std::string> finished;
        const SweepResult result = koopman::runSweep(
            session_, r, lookup_,
            [&](int, int, const std::string& label) { finished.push_back(label); });
        QCOMPARE(finished.size(), result.cells.size());
        std::map<std::string, double> flops;
        for (const SweepCell& c : result.cells) {
            koopman::FitRequest fit;
            fit.config = c.outcome.config;
            fit.validationFraction = r.validationFraction;
            flops[c.label()] = koopman::assessFit(session_, fit, lookup_).estimate.flops;
        }
        for (std::size_t i = 1; i < finished.size(); ++i)
            QVERIFY2(flops.at(finished[i - 1]) >= flops.at(finished[i]),
                     (finished[i - 1] + " started before the larger " + finished[i]).c_str());
        QVERIFY(finished.front() != result.cells.front().label()); // the order really changed
        for (std::size_t i = 0; i < result.cells.size(); ++i)
            QCOMPARE(result.cells[i].label(), small_.cells[i].label());
    }

    void delayRangeAddsOneSsmPerDelayCount() {
        SweepRequest r;
        r.bases = {"monomial"};
        r.models = {"linear"};
        r.degreeFrom = r.degreeTo = 1;
        r.delaysFrom = 1;
        r.delaysTo = 2;
        r.ssmBaseline = true;
        const auto result = run(r);
        QCOMPARE(result.cells.size(), std::size_t(4));
        for (int d : {1, 2}) {
            const SweepCell* ssm = result.baselineFor(d);
            QVERIFY(ssm);
            // Scored on the same samples as the Koopman models of its delay count.
            const SweepCell* klm = result.bestOf("monomial", "linear", d);
            QVERIFY(klm);
            QCOMPARE(ssm->outcome.test.samples, klm->outcome.test.samples);
        }
        QVERIFY(result.baselineFor(1)->outcome.test.samples >
                result.baselineFor(2)->outcome.test.samples);
    }

    void badRequestsNameTheParameter_data() {
        QTest::addColumn<QString>("field");
        QTest::addColumn<QString>("named");
        QTest::newRow("unknown basis") << "basis"
                                       << "unknown basis 'no-such-basis'";
        QTest::newRow("unknown model") << "model"
                                       << "unknown model 'no-such-model'";
        QTest::newRow("degrees out of order") << "degrees"
                                              << "degree range (ρ)";
        QTest::newRow("delays out of order") << "delays"
                                             << "delay range (d)";
        QTest::newRow("validation 0") << "validation"
                                      << "validation fraction";
        QTest::newRow("negative ridge") << "ridges"
                                        << "ridge (λ) values must be finite and >= 0";
    }
    void badRequestsNameTheParameter() {
        QFETCH(QString, field);
        QFETCH(QString, named);
        SweepRequest r = smallRequest();
        if (field == "basis")
            r.bases.push_back("no-such-basis");
        else if (field == "model")
            r.models.push_back("no-such-model");
        else if (field == "degrees")
            std::tie(r.degreeFrom, r.degreeTo) = std::make_pair(3, 2);
        else if (field == "delays")
            std::tie(r.delaysFrom, r.delaysTo) = std::make_pair(2, 1);
        else if (field == "ridges")
            r.ridges = {0.0, -1e-3};
        else
            r.validationFraction = 0.0;
        try {
            (void)run(r);
            QFAIL("no InputError");
        } catch (const koopman::InputError& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(named), e.what());
            QVERIFY2(!QString::fromUtf8(e.what()).contains(QStringLiteral("--")), e.what());
        }
    }

    void cancelledBeforeStartRunsNothing() {
        std::atomic<bool> cancel{true};
        const auto result = koopman::runSweep(session_, smallRequest(), lookup_, {}, &cancel);
        QVERIFY(result.cancelled);
        QVERIFY(result.cells.empty());
    }
};

QTEST_GUILESS_MAIN(SweepTest)
#include "SweepTest.moc"
