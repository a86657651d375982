// The KNM (METHOD.md §6) on a system it holds exactly, its K x K fit where N > K, and saved
// models of all three Koopman models predicting bit-identically after a JSON round trip.
#include "ModelTestSystems.h"
#include "TestSupport.h"
#include "koopman/Error.h"
#include "CoreBases.h"
#include "koopman/models/KoopmanNonlinearModel.h"
#include "koopman/models/LiftedKoopmanModel.h"
#include "koopman/models/MinNormSolver.h"
#include "koopman/models/SnapshotRegression.h"
#include "koopman/prep/SnapshotPairs.h"
#include "koopman/schema/FitParameters.h"

#include <QObject>
#include <QtTest>

using namespace koopman;
using kwmodels::basis;
using kwmodels::config;

namespace {

std::unique_ptr<KoopmanNonlinearModel> fittedKnm(const std::string& basisId, int degree, int delays,
                                                 const std::vector<Part>& train,
                                                 nlohmann::json extra = nlohmann::json::object()) {
    auto c = config("nonlinear", basisId, degree, delays, 1, 1);
    for (auto it = extra.begin(); it != extra.end(); ++it)
        setParameter(c, ParameterOwner::Basis, it.key(), it.value());
    const int p = koopmanBasisVariables(KoopmanKind::Nonlinear, 1, 1, delays);
    auto model = std::make_unique<KoopmanNonlinearModel>(c, basis(basisId, p, degree, extra));
    model->fit(train);
    return model;
}

nlohmann::json throughText(const nlohmann::json& j) { return nlohmann::json::parse(j.dump()); }

} // namespace

class NonlinearModelTest : public QObject {
    Q_OBJECT
private slots:
    // y_{k+1} = 0.5 y − 0.2 y² + 0.3 u y + 0.1 u is a degree-2 polynomial of [ζ; u]: the KNM with
    // a degree-2 monomial basis recovers it, free run and h-step alike.
    void polynomialSystemRecovered_data() {
        QTest::addColumn<int>("delays");
        QTest::newRow("d=0") << 0;
        QTest::newRow("d=1") << 1;
    }
    void polynomialSystemRecovered() {
        QFETCH(int, delays);
        const auto model = fittedKnm("monomial", 2, delays,
                                     {kwmodels::polynomialPart(200, 1), kwmodels::polynomialPart(50, 2)});
        const Part test = kwmodels::polynomialPart(300, 3);
        const Trajectory t = model->simulate(test);
        QVERIFY(!t.diverged);
        QCOMPARE(t.first, Index(delays + 1));
        QVERIFY2(kwmodels::nrmse(test.y, t) < 1e-8, qPrintable(QString::number(kwmodels::nrmse(test.y, t))));
        const Trajectory ahead = model->predictAhead(test, 3);
        QCOMPARE(ahead.first, Index(delays + 3));
        QVERIFY(kwmodels::nrmse(test.y, ahead) < 1e-8);
        const auto dims = model->dimensions();
        QCOMPARE(dims.variables, delays == 0 ? 2 : 4);
        QCOMPARE(dims.regressorDim, *dims.liftedDim);
        QCOMPARE(dims.targetDim, std::uint64_t(1));
    }

    // N = 35 (monomial degree 3 in p = 4) on K = 20 pairs: the fit goes through the K x K form
    // and equals the N x N form's minimum-norm W; it interpolates the training targets.
    void kernelFormWhenWiderThanData() {
        const Part train = kwmodels::polynomialPart(22, 4); // d = 1: pairs k = 1 … 20
        const DelayEmbedding e{1, 1, 1};
        const SnapshotPairs pairs = snapshotPairs({train}, e);
        QCOMPARE(pairs.count(), Index(20));
        const LiftedState lifted(basis("monomial", 4, 3));
        const OutputPredictionProblem problem(pairs, lifted);
        QCOMPARE(problem.regressorDim(), Index(35));
        LeastSquaresOptions gram;
        gram.form = LeastSquaresForm::Gram;
        LeastSquaresOptions kernel;
        kernel.form = LeastSquaresForm::Kernel;
        kernel.blockRows = 6; // several blocks of R Rᵀ
        const Matrix wGram = fitLeastSquares(problem, gram);
        const Matrix wKernel = fitLeastSquares(problem, kernel);
        QVERIFY2((wGram - wKernel).norm() <= 1e-8 * wKernel.norm(),
                 qPrintable(QString::number((wGram - wKernel).norm() / wKernel.norm())));

        const auto model = fittedKnm("monomial", 3, 1, {train});
        QVERIFY((model->w() - wKernel).norm() <= 1e-8 * wKernel.norm()); // other block size
        const Trajectory oneStep = model->predictAhead(train, 1);
        QVERIFY((oneStep.y - train.y).cwiseAbs().maxCoeff() < 1e-8);
    }

    // Gaussian centers and σ, matrices and parameters go through JSON text and back: the
    // loaded model predicts the very same doubles.
    void savedGaussianModelsPredictBitIdentically() {
        const std::vector<Part> train{kwmodels::polynomialPart(200, 5)};
        const Part test = kwmodels::polynomialPart(120, 6);
        const nlohmann::json extra{{"sigma", 0.7}, {"seed", 7}};

        const auto knm = fittedKnm("gaussian", 4, 1, train, extra);
        const nlohmann::json saved = throughText(knm->toJson());
        QCOMPARE(saved["model"].get<std::string>(), std::string("nonlinear"));
        QCOMPARE(saved["parameters"]["seed"].get<int>(), 7);
        QCOMPARE(saved["W"]["rows"].get<int>(), 1);
        const auto knmBack = KoopmanNonlinearModel::fromJson(saved, kwtest::core_bases::load(saved["basis"]));
        QVERIFY(knmBack->simulate(test).y == knm->simulate(test).y);
        QVERIFY(knmBack->predictAhead(test, 5).y == knm->predictAhead(test, 5).y);
        QCOMPARE(knmBack->config().basisParams["sigma"].get<double>(), 0.7);

        for (const KoopmanKind kind : {KoopmanKind::Linear, KoopmanKind::Bilinear}) {
            for (const Rollout r : {Rollout::Lifted, Rollout::Relifted}) {
                auto c = config(toString(kind), "gaussian", 4, 1, 1, 1);
                for (auto it = extra.begin(); it != extra.end(); ++it)
                    setParameter(c, ParameterOwner::Basis, it.key(), it.value());
                c.rollout = r;
                LiftedKoopmanModel model(kind, c, basis("gaussian", 3, 4, extra));
                model.fit(train);
                const nlohmann::json j = throughText(model.toJson());
                QCOMPARE(j.contains("H"), kind == KoopmanKind::Bilinear);
                const auto back = LiftedKoopmanModel::fromJson(kind, j, kwtest::core_bases::load(j["basis"]));
                QCOMPARE(back->config().rollout, r);
                QVERIFY(back->a() == model.a());
                QVERIFY(back->simulate(test).y == model.simulate(test).y);
            }
        }
    }

    void malformedSavedModelNamesTheField() {
        const auto knm = fittedKnm("monomial", 2, 1, {kwmodels::polynomialPart(100, 7)});
        const nlohmann::json good = knm->toJson();
        const auto load = [](const nlohmann::json& j) {
            return KoopmanNonlinearModel::fromJson(j, kwtest::core_bases::load(j["basis"]));
        };
        const auto expectError = [&](nlohmann::json j, const char* needle) {
            try {
                (void)load(j);
                QFAIL("no error");
            } catch (const InputError& e) {
                QVERIFY2(std::string(e.what()).find(needle) != std::string::npos, e.what());
            }
        };
        nlohmann::json j = good;
        j.erase("W");
        expectError(j, "'W'");
        j = good;
        j["W"]["data"].erase(0);
        expectError(j, "'W'");
        j = good;
        j["W"]["cols"] = 3;
        j["W"]["data"] = {1, 2, 3};
        expectError(j, "'W'");
        j = good;
        j["parameters"].erase("delays");
        expectError(j, "parameters.delays");
        j = good;
        j["model"] = "linear";
        expectError(j, "'model'");
        QVERIFY_THROWS_EXCEPTION(InputError, (void)LiftedKoopmanModel::fromJson(
                                                 KoopmanKind::Linear, good,
                                                 kwtest::core_bases::load(good["basis"])));
    }

    void unstableFitDiverges() {
        const auto step = [](const Vector& y, const Vector& u) { return Vector(1.5 * y + u); };
        const Part train = kwmodels::simulatePart(kwmodels::uniform(20, 1, -1, 1, 12),
                                                  Vector::Constant(1, 0.1), step);
        const auto model = fittedKnm("monomial", 1, 0, {train});
        const Trajectory t = model->simulate(kwmodels::slice(
            kwmodels::simulatePart(kwmodels::uniform(100, 1, -1, 1, 3), Vector::Constant(1, 0.3),
                                   [](auto& y, auto&) { return Vector(0.9 * y); }),
            0, 100));
        QVERIFY(t.diverged);
        QVERIFY(t.divergedAt > 1);
        QVERIFY(t.y.allFinite());
    }
};

QTEST_GUILESS_MAIN(NonlinearModelTest)
#include "NonlinearModelTest.moc"
