// Values of every family against hand-computed closed forms at a few points, and ψ's layout
// [v; h̃(v); 1] (METHOD.md §4, §5).
#include "TestSupport.h"

#include "koopman/Error.h"
#include "CoreBases.h"
#include "koopman/lifting/FourierBasis.h"
#include "koopman/lifting/GaussianBasis.h"
#include "koopman/lifting/HermiteBasis.h"
#include "koopman/lifting/LiftedState.h"
#include "koopman/lifting/MonomialBasis.h"
#include "koopman/lifting/SparseFourierBasis.h"

#include <QObject>
#include <QtTest>

#include <cmath>

using namespace koopman;
using nlohmann::json;

namespace {

const double kPi = 3.14159265358979323846;

Vector evaluateOne(const Basis& basis, const Vector& v) {
    Matrix out(1, basis.liftedSize());
    basis.evaluate(v.transpose(), out);
    return out.row(0).transpose();
}

/// Column of h̃ whose saved multiplier vectors are (a, b) (Fourier families).
Index fourierColumn(const Basis& basis, const std::vector<int>& a, const std::vector<int>& b) {
    const json saved = basis.toJson();
    for (std::size_t t = 0; t < saved["sin"].size(); ++t)
        if (saved["sin"][t] == json(a) && saved["cos"][t] == json(b))
            return Index(t);
    return -1;
}

Index exponentColumn(const Basis& basis, const std::vector<int>& s) {
    const json saved = basis.toJson();
    for (std::size_t t = 0; t < saved["exponents"].size(); ++t)
        if (saved["exponents"][t] == json(s))
            return Index(t);
    return -1;
}

} // namespace

class BasisValuesTest : public QObject {
    Q_OBJECT

private slots:
    void monomialValues();
    void hermiteValues();
    void gaussianValues();
    void fourierValues();
    void sparseFourierValues();
    void liftedStateLayout();
    void badShapesAreErrors();
};

void BasisValuesTest::monomialValues() {
    const auto basis = MonomialBasis::create(3, json{{"degree", 3}});
    const Vector v = (Vector(3) << 0.5, -2.0, 3.0).finished();
    const Vector h = evaluateOne(*basis, v);
    QCOMPARE(h.size(), Index(16)); // N_h = C(6,3) − 1 = 19, minus the 3 linear terms
    // The order of MultiIndex.h: degree 2 first, v1² first.
    QCOMPARE(h[0], 0.25);  // v1²
    QCOMPARE(h[1], -1.0);  // v1 v2
    QCOMPARE(h[2], 1.5);   // v1 v3
    QCOMPARE(h[3], 4.0);   // v2²
    QCOMPARE(h[4], -6.0);  // v2 v3
    QCOMPARE(h[5], 9.0);   // v3²
    QCOMPARE(h[6], 0.125); // v1³
    QCOMPARE(h[exponentColumn(*basis, {1, 1, 1})], -3.0);
    QCOMPARE(h[exponentColumn(*basis, {0, 1, 2})], -18.0);
    QCOMPARE(h[h.size() - 1], 27.0); // v3³ last
}

void BasisValuesTest::hermiteValues() {
    const auto basis = HermiteBasis::create(2, json{{"degree", 5}});
    for (double x : {-1.3, -0.4, 0.0, 0.7, 2.0}) {
        const double y = 0.3 - x / 2;
        const Vector h = evaluateOne(*basis, (Vector(2) << x, y).finished());
        const double h2 = 4 * x * x - 2;
        const double h3 = 8 * x * x * x - 12 * x;
        const double h4 = 16 * std::pow(x, 4) - 48 * x * x + 12;
        const double h5 = 32 * std::pow(x, 5) - 160 * std::pow(x, 3) + 120 * x;
        KW_EXPECT_NEAR(h[exponentColumn(*basis, {2, 0})], h2, 1e-13);
        KW_EXPECT_NEAR(h[exponentColumn(*basis, {3, 0})], h3, 1e-13);
        KW_EXPECT_NEAR(h[exponentColumn(*basis, {4, 0})], h4, 1e-12);
        KW_EXPECT_NEAR(h[exponentColumn(*basis, {5, 0})], h5, 1e-12);
        // A mixed term: H_1(x) H_2(y) = 2x (4y² − 2).
        KW_EXPECT_NEAR(h[exponentColumn(*basis, {1, 2})], 2 * x * (4 * y * y - 2), 1e-13);
        KW_EXPECT_NEAR(h[exponentColumn(*basis, {3, 2})], h3 * (4 * y * y - 2), 1e-12);
    }
    QCOMPARE(exponentColumn(*basis, {1, 0}), Index(-1)); // degree one is v itself in ψ
}

void BasisValuesTest::gaussianValues() {
    const auto basis = GaussianBasis::create(2, json{{"degree", 3}, {"sigma", 0.5}, {"seed", 3}});
    const Matrix& c = basis->centers();
    const Vector v = (Vector(2) << 0.2, -0.1).finished();
    const Vector h = evaluateOne(*basis, v);
    for (int i = 0; i < 3; ++i) {
        const double d2 = std::pow(0.2 - c(i, 0), 2) + std::pow(-0.1 - c(i, 1), 2);
        KW_EXPECT_NEAR(h[i], std::exp(-d2 / 0.25), 1e-15);
    }
    // At a center the function is 1.
    const Vector atCenter = evaluateOne(*basis, c.row(1).transpose());
    QCOMPARE(atCenter[1], 1.0);
}

void BasisValuesTest::fourierValues() {
    const auto basis = FourierBasis::create(2, json{{"degree", 2}});
    QCOMPARE(basis->size(), Index(24));
    const double x = 0.13, y = -0.41;
    const Vector h = evaluateOne(*basis, (Vector(2) << x, y).finished());
    // The documented order: v1 the fastest digit, codes 1 = sin j=1, 2 = cos j=1, 3 = sin j=2 …
    KW_EXPECT_NEAR(h[0], std::sin(2 * kPi * x), 1e-15);
    KW_EXPECT_NEAR(h[1], std::cos(2 * kPi * x), 1e-15);
    KW_EXPECT_NEAR(h[2], std::sin(4 * kPi * x), 1e-15);
    KW_EXPECT_NEAR(h[3], std::cos(4 * kPi * x), 1e-15);
    KW_EXPECT_NEAR(h[4], std::sin(2 * kPi * y), 1e-15); // n = 5: codes (0, 1)
    KW_EXPECT_NEAR(h[5], std::sin(2 * kPi * x) * std::sin(2 * kPi * y), 1e-15);
    KW_EXPECT_NEAR(h[23], std::cos(4 * kPi * x) * std::cos(4 * kPi * y), 1e-15);
    const Index mixed = fourierColumn(*basis, {0, 2}, {1, 0}); // cos(2πx) sin(4πy)
    QVERIFY(mixed >= 0);
    KW_EXPECT_NEAR(h[mixed], std::cos(2 * kPi * x) * std::sin(4 * kPi * y), 1e-15);

    // Every product of the incremental walk against a direct evaluation from its saved
    // multipliers: p = 3 (124 functions) and the paper's 3D case p = 7 (78,124).
    for (const int p : {3, 7}) {
        const auto big = FourierBasis::create(p, json{{"degree", 2}});
        Vector v(p);
        for (int i = 0; i < p; ++i)
            v[i] = 0.9 * std::sin(1.7 * i + 0.3);
        const Vector hb = evaluateOne(*big, v);
        const json saved = big->toJson();
        QCOMPARE(Index(saved["sin"].size()), hb.size());
        for (Index t = 0; t < hb.size(); ++t) {
            double expected = 1;
            int factors = 0;
            for (int i = 0; i < p; ++i) {
                const int a = saved["sin"][t][i], b = saved["cos"][t][i];
                QVERIFY(a == 0 || b == 0);
                factors += (a > 0 || b > 0);
                if (a > 0)
                    expected *= std::sin(2 * kPi * a * v[i]);
                if (b > 0)
                    expected *= std::cos(2 * kPi * b * v[i]);
            }
            QVERIFY(factors > 0); // never the all-ones product
            KW_EXPECT_NEAR(hb[t], expected, 1e-14);
        }
    }
}

void BasisValuesTest::sparseFourierValues() {
    const auto basis = SparseFourierBasis::create(3, json{{"degree", 2}});
    QCOMPARE(basis->size(), Index(27));
    const Vector v = (Vector(3) << 0.21, -0.6, 0.37).finished();
    const Vector h = evaluateOne(*basis, v);
    // Degree one: the sines, then the cosines, variable by variable.
    for (int i = 0; i < 3; ++i) {
        KW_EXPECT_NEAR(h[i], std::sin(2 * kPi * v[i]), 1e-15);
        KW_EXPECT_NEAR(h[3 + i], std::cos(2 * kPi * v[i]), 1e-15);
    }
    // sin(2π·2·v1)·cos(2π·v3): a_1 = 2 is a frequency multiplier, not a power, and the term
    // has Σa + Σb = 3, so it is in the ρ = 3 basis (C(9,3) − 1 = 83) and not at ρ = 2.
    QCOMPARE(fourierColumn(*basis, {2, 0, 0}, {0, 0, 1}), Index(-1));
    const auto cubic = SparseFourierBasis::create(3, json{{"degree", 3}});
    QCOMPARE(cubic->size(), Index(83));
    const Index t = fourierColumn(*cubic, {2, 0, 0}, {0, 0, 1});
    QVERIFY(t >= 0);
    KW_EXPECT_NEAR(evaluateOne(*cubic, v)[t], std::sin(4 * kPi * 0.21) * std::cos(2 * kPi * 0.37),
                   1e-15);
    const Index sin2 = fourierColumn(*basis, {0, 2, 0}, {0, 0, 0});
    KW_EXPECT_NEAR(h[sin2], std::sin(4 * kPi * -0.6), 1e-15);
    const Index sinCos = fourierColumn(*basis, {1, 0, 0}, {1, 0, 0}); // sin·cos of one variable
    KW_EXPECT_NEAR(h[sinCos], std::sin(2 * kPi * 0.21) * std::cos(2 * kPi * 0.21), 1e-15);
    QCOMPARE(fourierColumn(*basis, {1, 1, 1}, {0, 0, 0}), Index(-1)); // degree 3: not at ρ = 2
}

void BasisValuesTest::liftedStateLayout() {
    const Vector v = (Vector(2) << 0.5, -0.25).finished();
    const LiftedState monomial(
        std::shared_ptr<const Basis>(MonomialBasis::create(2, json{{"degree", 2}})));
    QCOMPARE(monomial.dimension(), Index(2 + 3 + 1)); // N = N_h + 1 = C(4,2)
    const Vector z = monomial.liftOne(v);
    const Vector expected = (Vector(6) << 0.5, -0.25, 0.25, -0.125, 0.0625, 1.0).finished();
    QCOMPARE(z, expected);

    const LiftedState gaussian(
        std::shared_ptr<const Basis>(GaussianBasis::create(2, json{{"degree", 4}})));
    QCOMPARE(gaussian.dimension(), Index(2 + 4 + 1)); // N = p + N_h + 1
    const Vector zg = gaussian.liftOne(v);
    QCOMPARE(zg[0], 0.5);
    QCOMPARE(zg[1], -0.25);
    QCOMPARE(zg[6], 1.0);
    // Conformance dimensions: p = 4 (KLM) and p = 6 (KNM) at ρ = 2.
    const auto lifted = [](const char* id, int p) {
        return LiftedState(kwtest::core_bases::create(id, p, json{{"degree", 2}})).dimension();
    };
    QCOMPARE(lifted("monomial", 4), Index(15));
    QCOMPARE(lifted("monomial", 6), Index(28));
    QCOMPARE(lifted("fourier", 4), Index(629));
    QCOMPARE(lifted("sparse-fourier", 4), Index(49));
    QCOMPARE(lifted("sparse-fourier", 6), Index(97));
    QCOMPARE(lifted("gaussian", 6), Index(9));
}

void BasisValuesTest::badShapesAreErrors() {
    const auto basis = MonomialBasis::create(3, json{{"degree", 2}});
    Matrix out(4, 6);
    QVERIFY_THROWS_EXCEPTION(InputError, basis->evaluate(Matrix::Zero(4, 2), out));
    Matrix wrong(4, 5);
    QVERIFY_THROWS_EXCEPTION(InputError, basis->evaluate(Matrix::Zero(4, 3), wrong));
    const LiftedState psi(
        std::shared_ptr<const Basis>(FourierBasis::create(2, json{{"degree", 1}})));
    QVERIFY_THROWS_EXCEPTION(InputError, (void)psi.lift(Matrix::Zero(3, 3)));
}

QTEST_GUILESS_MAIN(BasisValuesTest)
#include "BasisValuesTest.moc"
