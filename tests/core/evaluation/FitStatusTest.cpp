// One status mapping for every exception (FitStatusOf.h): each exception type thrown from a
// model's fit comes back with the same status and reason through runFit, through its
// validation fit, and through a sweep cell; what escapes runFit is mapped the same in a cell.
#include "ScriptedModel.h"
#include "TestSupport.h"

#include "koopman/Error.h"
#include "koopman/data/SessionIo.h"
#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/FitStatusOf.h"
#include "koopman/evaluation/Sweep.h"

#include <QtTest>

#include <functional>
#include <new>
#include <stdexcept>

using koopman::FitStatus;
using koopman::Index;
using koopman::Part;

/// The exception of each row: thrown by a call of `raise`.
using Raise = std::function<void()>;

Q_DECLARE_METATYPE(koopman::FitStatus)
Q_DECLARE_METATYPE(Raise)

namespace {

/// A basis-free model whose fit number `throwOnFit` (1-based) calls `raise`; the others fit.
/// `throwOnEstimate` makes the sizing throw instead, before runFit's fit.
class ThrowingModelFactory : public koopman::ModelFactory {
public:
    Raise raise;
    int throwOnFit = 1;
    bool throwOnEstimate = false;
    mutable int fits = 0;

    bool needsBasis() const override { return false; }
    int basisVariables(int, int, int) const override { return 0; }
    koopman::ModelDimensions dimensions(const koopman::ModelConfig&,
                                        const koopman::BasisFactory*) const override {
        koopman::ModelDimensions d;
        d.regressorDim = 3;
        return d;
    }
    koopman::ResourceEstimate estimate(const koopman::ModelConfig&, const koopman::ModelDimensions&,
                                       std::uint64_t, std::uint64_t) const override {
        if (throwOnEstimate)
            raise();
        return {1000.0, 1e3, "scripted"};
    }
    std::unique_ptr<koopman::Model> create(const koopman::ModelConfig& config,
                                           const koopman::BasisFactory*) const override {
        struct Throwing : kwtest::ScriptedModel {
            const ThrowingModelFactory* owner;
            Throwing(const ThrowingModelFactory* o, int d)
                : ScriptedModel(d, [](const Part&, Index, Index) { return 0.1; }), owner(o) {}
            void fit(const std::vector<Part>&, koopman::CancelFlag) override {
                if (++owner->fits == owner->throwOnFit)
                    owner->raise();
            }
        };
        return std::make_unique<Throwing>(this, config.delays);
    }
    std::unique_ptr<koopman::Model> load(const nlohmann::json&,
                                         const koopman::BasisFactory*) const override {
        return nullptr;
    }
};

koopman::PluginLookup lookupOf(const ThrowingModelFactory& factory) {
    koopman::PluginLookup l;
    l.basis = [](const std::string&) { return nullptr; };
    l.model = [&factory](const std::string& id) -> const koopman::ModelFactory* {
        return id == "throwing" ? &factory : nullptr;
    };
    return l;
}

koopman::FitRequest fitRequest(double validation = 0.0) {
    koopman::FitRequest r;
    r.config.model = "throwing";
    r.config.delays = 1;
    r.validationFraction = validation;
    return r;
}

/// A sweep of one cell: the throwing model as the baseline of d = 1.
koopman::SweepRequest sweepRequest() {
    koopman::SweepRequest r;
    r.models = {"throwing"};
    r.delaysFrom = r.delaysTo = 1;
    r.jobs = 1;
    return r;
}

} // namespace

class FitStatusTest : public QObject {
    Q_OBJECT

    koopman::Session session_;

private slots:
    void initTestCase() {
        session_ = koopman::loadSession(kwtest::dataDir() / "conformance" / "pendulum-session");
    }

    void eachException_data() {
        QTest::addColumn<Raise>("raise");
        QTest::addColumn<FitStatus>("status");
        QTest::addColumn<QString>("reason");
        // The documented table (docs/method-notes.md, "Status of an exception").
        QTest::newRow("InputError") << Raise([] { throw koopman::InputError("bad row 3"); })
                                    << FitStatus::Failed << "bad row 3";
        QTest::newRow("NumericalError")
            << Raise([] { throw koopman::NumericalError("singular system"); }) << FitStatus::Failed
            << "singular system";
        QTest::newRow("RefusedError")
            << Raise([] { throw koopman::RefusedError("too many functions"); })
            << FitStatus::Refused << "too many functions";
        QTest::newRow("CancelledError")
            << Raise([] { throw koopman::CancelledError("ssm: fit cancelled"); })
            << FitStatus::Failed << "cancelled";
        QTest::newRow("bad_alloc") << Raise([] { throw std::bad_alloc(); }) << FitStatus::Failed
                                   << "out of memory while fitting";
        QTest::newRow("runtime_error") << Raise([] { throw std::runtime_error("plugin bug"); })
                                       << FitStatus::Failed << "plugin bug";
        QTest::newRow("not a std::exception") << Raise([] { throw 42; }) << FitStatus::Failed
                                              << "unknown error (not a std::exception)";
    }

    void eachException() {
        QFETCH(Raise, raise);
        QFETCH(FitStatus, status);
        QFETCH(QString, reason);
        const std::string why = reason.toStdString();

        // The mapping itself.
        std::string mapped;
        try {
            raise();
        } catch (...) {
            QCOMPARE(koopman::statusOf(std::current_exception(), mapped), status);
        }
        QCOMPARE(mapped, why);

        // Thrown by the fit: runFit, and a sweep cell, report it alike.
        ThrowingModelFactory factory;
        factory.raise = raise;
        const koopman::FitOutcome fit = koopman::runFit(session_, fitRequest(), lookupOf(factory));
        QCOMPARE(fit.status, status);
        QCOMPARE(fit.reason, why);
        QCOMPARE(fit.train.status, status);
        QCOMPARE(fit.test.status, status);
        QVERIFY(!fit.model);

        factory.fits = 0;
        const koopman::SweepResult sweep =
            koopman::runSweep(session_, sweepRequest(), lookupOf(factory));
        QCOMPARE(sweep.cells.size(), std::size_t(1));
        QCOMPARE(sweep.cells[0].outcome.status, status);
        QCOMPARE(sweep.cells[0].outcome.reason, why);

        // Thrown by the validation fit (the second fit of runFit): the same status and reason,
        // as the validation score's status and warning; the fit itself stands.
        factory.fits = 0;
        factory.throwOnFit = 2;
        const koopman::FitOutcome validated =
            koopman::runFit(session_, fitRequest(0.2), lookupOf(factory));
        QCOMPARE(validated.status, FitStatus::Ok);
        QVERIFY(validated.validation);
        QCOMPARE(validated.validation->status, status);
        QCOMPARE(validated.validation->warnings,
                 std::vector<std::string>{"validation fit: " + why});

        // Escaping runFit (thrown while sizing the fit): runFit lets it through, a sweep cell
        // maps it with the same function.
        factory.throwOnEstimate = true;
        bool escaped = false;
        try {
            (void)koopman::runFit(session_, fitRequest(), lookupOf(factory));
        } catch (...) {
            escaped = true;
        }
        QVERIFY(escaped);
        const koopman::SweepResult escapedSweep =
            koopman::runSweep(session_, sweepRequest(), lookupOf(factory));
        QCOMPARE(escapedSweep.cells.size(), std::size_t(1));
        QCOMPARE(escapedSweep.cells[0].outcome.status, status);
        QCOMPARE(escapedSweep.cells[0].outcome.reason, why);
        QCOMPARE(escapedSweep.cells[0].outcome.test.status, status);
    }

    void aRaisedCancelIsCancelledWhateverWasThrown() {
        std::atomic<bool> cancel{true};
        std::string reason;
        try {
            throw koopman::NumericalError("interrupted mid-block");
        } catch (...) {
            QCOMPARE(koopman::statusOf(std::current_exception(), reason, &cancel),
                     FitStatus::Failed);
        }
        QCOMPARE(reason, std::string("cancelled"));
    }

    void cancelledIsNotARefusal() {
        // Its own type: code that catches refusals does not swallow a cancel.
        bool asRefusal = false;
        try {
            throw koopman::CancelledError("cancelled");
        } catch (const koopman::RefusedError&) {
            asRefusal = true;
        } catch (const koopman::CancelledError&) {
        }
        QVERIFY(!asRefusal);
    }
};

QTEST_GUILESS_MAIN(FitStatusTest)
#include "FitStatusTest.moc"
