// Block evaluation equals one-sample evaluation bit for bit, whatever the block size, and a
// basis saved with toJson() and rebuilt with load() evaluates bit-identically (a saved model
// reproduces its numbers). Tampered saves are refused with the field named.
#include "TestSupport.h"

#include "koopman/Error.h"
#include "CoreBases.h"
#include "koopman/lifting/LiftedState.h"

#include <QObject>
#include <QtTest>

#include <random>

using namespace koopman;
using nlohmann::json;

namespace {

Matrix randomSamples(Index rows, int p, unsigned seed) {
    std::mt19937 g(seed);
    std::uniform_real_distribution<double> u(-1.3, 1.3); // test data leave [-1, 1]
    Matrix v(rows, p);
    for (Index r = 0; r < rows; ++r)
        for (int j = 0; j < p; ++j)
            v(r, j) = u(g);
    return v;
}

struct Case {
    const char* id;
    int p;
    json params;
};

std::vector<Case> cases() {
    return {{"monomial", 4, {{"degree", 3}}},
            {"hermite", 3, {{"degree", 4}}},
            {"gaussian", 6, {{"degree", 5}, {"sigma", 0.7}, {"seed", 7}}},
            {"fourier", 3, {{"degree", 2}}},
            {"fourier", 1, {{"degree", 3}}},
            {"sparse-fourier", 4, {{"degree", 3}}}};
}

} // namespace

class BlockAndSaveTest : public QObject {
    Q_OBJECT

private slots:
    void blockEqualsOneSample();
    void saveLoadIsBitIdentical();
    void tamperedSavesAreRefused();
};

void BlockAndSaveTest::blockEqualsOneSample() {
    for (const Case& c : cases()) {
        const auto basis = kwtest::core_bases::create(c.id, c.p, c.params);
        // 600 rows span three of the internal row chunks, the last one partial.
        const Matrix v = randomSamples(600, c.p, 17);
        Matrix block(v.rows(), basis->liftedSize());
        basis->evaluate(v, block);
        QVERIFY2(block.allFinite(), c.id);
        for (Index r : {Index(0), Index(1), Index(255), Index(256), Index(511), Index(599)}) {
            Matrix one(1, basis->liftedSize());
            basis->evaluate(v.row(r), one);
            QVERIFY2(one.row(0) == block.row(r), c.id);
        }
        // A block that is a view into a larger matrix (rows and columns of ψ's output).
        const LiftedState psi(kwtest::core_bases::create(c.id, c.p, c.params));
        Matrix wide = Matrix::Constant(v.rows() + 3, psi.dimension() + 2, -7.0);
        psi.lift(v, wide.block(2, 1, v.rows(), psi.dimension()));
        QVERIFY2(wide.block(2, 1 + c.p, v.rows(), basis->liftedSize()) == block, c.id);
        QVERIFY2(wide.block(2, 1, v.rows(), c.p) == v, c.id);
        QVERIFY2(wide.col(psi.dimension()).segment(2, v.rows()).isOnes(0.0), c.id);
        QCOMPARE(wide(0, 0), -7.0);
        QCOMPARE(wide(1, psi.dimension()), -7.0);
    }
}

void BlockAndSaveTest::saveLoadIsBitIdentical() {
    for (const Case& c : cases()) {
        const auto original = kwtest::core_bases::create(c.id, c.p, c.params);
        // Through text, as a saved model goes.
        const json saved = json::parse(original->toJson().dump());
        QCOMPARE(saved["id"].get<std::string>(), std::string(c.id));
        QCOMPARE(saved["variables"].get<int>(), c.p);
        const auto loaded = kwtest::core_bases::load(saved);
        QCOMPARE(loaded->id(), original->id());
        QCOMPARE(loaded->size(), original->size());
        QVERIFY(loaded->toJson() == original->toJson());
        const Matrix v = randomSamples(300, c.p, 5);
        Matrix a(v.rows(), original->liftedSize()), b(v.rows(), loaded->liftedSize());
        original->evaluate(v, a);
        loaded->evaluate(v, b);
        QVERIFY2(a == b, c.id);
    }
}

void BlockAndSaveTest::tamperedSavesAreRefused() {
    const auto expectError = [](const json& saved, const char* needle) {
        try {
            (void)kwtest::core_bases::load(saved);
            QFAIL(qPrintable(QStringLiteral("no InputError for ") + needle));
        } catch (const InputError& e) {
            QVERIFY2(std::string(e.what()).find(needle) != std::string::npos, e.what());
        }
    };
    json monomial = kwtest::core_bases::create("monomial", 3, {{"degree", 2}})->toJson();
    std::swap(monomial["exponents"][0], monomial["exponents"][1]);
    expectError(monomial, "exponents[0]");
    json fourier = kwtest::core_bases::create("fourier", 2, {{"degree", 1}})->toJson();
    fourier["cos"][3][0] = 2;
    expectError(fourier, "'cos' multipliers");
    json gaussian = kwtest::core_bases::create("gaussian", 2, {{"degree", 2}})->toJson();
    gaussian["centers"][1].erase(1);
    expectError(gaussian, "centers[1]");
    json sparse = kwtest::core_bases::create("sparse-fourier", 2, {{"degree", 2}})->toJson();
    sparse.erase("sin");
    expectError(sparse, "field 'sin'");
    json noVariables = kwtest::core_bases::create("hermite", 2, {{"degree", 2}})->toJson();
    noVariables.erase("variables");
    expectError(noVariables, "'variables'");
    expectError(json{{"id", "wavelet"}}, "unknown basis 'wavelet'");

    // Saved Gaussian centers are used as saved, not redrawn from the seed.
    json moved = kwtest::core_bases::create("gaussian", 2, {{"degree", 1}})->toJson();
    moved["centers"] = json::array({json::array({0.25, -0.5})});
    const auto basis = kwtest::core_bases::load(moved);
    Matrix out(1, 1);
    basis->evaluate((Matrix(1, 2) << 0.25, -0.5).finished(), out);
    QCOMPARE(out(0, 0), 1.0);
}

QTEST_GUILESS_MAIN(BlockAndSaveTest)
#include "BlockAndSaveTest.moc"
