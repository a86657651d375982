// N_h of METHOD.md §4: the closed forms (dims::), the sizes of the bases actually built, the
// paper's numbers, saturation, and the refusal of absurd sizes before anything is allocated.
#include "TestSupport.h"

#include "koopman/Error.h"
#include "CoreBases.h"
#include "koopman/lifting/Dimensions.h"
#include "koopman/lifting/FourierBasis.h"
#include "koopman/lifting/MultiIndex.h"

#include <QObject>
#include <QtTest>

#include <set>

using namespace koopman;
using nlohmann::json;

class BasisDimensionsTest : public QObject {
    Q_OBJECT

private slots:
    void paperDimensions_data();
    void paperDimensions();
    void builtSizesEqualClosedForms();
    void gaussianSizeIsDegree();
    void binomialSaturates();
    void absurdBasesAreRefused();
    void graded_order();
    void badParametersNameTheParameter_data();
    void badParametersNameTheParameter();
};

void BasisDimensionsTest::paperDimensions_data() {
    QTest::addColumn<int>("p");
    QTest::addColumn<quint64>("monomial");
    QTest::addColumn<quint64>("fourier");
    QTest::addColumn<quint64>("sparseFourier");
    // ρ = 2, the paper's p for its 2D (3, 4) and 3D (7, 10) robots.
    QTest::newRow("p=3") << 3 << quint64(9) << quint64(124) << quint64(27);
    QTest::newRow("p=4") << 4 << quint64(14) << quint64(624) << quint64(44);
    QTest::newRow("p=7") << 7 << quint64(35) << quint64(78124) << quint64(119);
    QTest::newRow("p=10") << 10 << quint64(65) << quint64(9765624) << quint64(230);
}

void BasisDimensionsTest::paperDimensions() {
    QFETCH(int, p);
    QFETCH(quint64, monomial);
    QFETCH(quint64, fourier);
    QFETCH(quint64, sparseFourier);
    const json params{{"degree", 2}};
    QCOMPARE(quint64(kwtest::core_bases::dimension("monomial", p, params)), monomial);
    QCOMPARE(quint64(kwtest::core_bases::dimension("hermite", p, params)), monomial);
    QCOMPARE(quint64(kwtest::core_bases::dimension("fourier", p, params)), fourier);
    QCOMPARE(quint64(kwtest::core_bases::dimension("sparse-fourier", p, params)), sparseFourier);
    // The paper's ρ = 2 sparse form: 4p + C(2p, 2).
    QCOMPARE(quint64(4 * p + p * (2 * p - 1)), sparseFourier);
}

void BasisDimensionsTest::builtSizesEqualClosedForms() {
    for (const std::string id : {"monomial", "hermite", "fourier", "sparse-fourier"})
        for (int p = 1; p <= 4; ++p)
            for (int degree = 1; degree <= 4; ++degree) {
                const json params{{"degree", degree}};
                const auto basis = kwtest::core_bases::create(id, p, params);
                const std::uint64_t closed = kwtest::core_bases::dimension(id, p, params);
                QCOMPARE(std::uint64_t(basis->size()), closed);
                QCOMPARE(basis->variables(), p);
                // What the basis really enumerates: the saved function lists.
                const json saved = basis->toJson();
                const std::size_t listed =
                    saved.contains("exponents") ? saved["exponents"].size() : saved["sin"].size();
                const std::uint64_t expectedListed =
                    basis->containsLinearTerms() ? closed - std::uint64_t(p) : closed;
                QCOMPARE(std::uint64_t(listed), expectedListed);
                QCOMPARE(basis->liftedSize(), Index(expectedListed));
            }
    // Independent counts: C(p+ρ, ρ) − 1 by Pascal's rule, (1+2ρ)^p − 1 by multiplication.
    std::uint64_t pascal[30][30] = {};
    for (int n = 0; n < 30; ++n) {
        pascal[n][0] = 1;
        for (int k = 1; k <= n; ++k)
            pascal[n][k] = pascal[n - 1][k - 1] + (k < n ? pascal[n - 1][k] : 0);
    }
    for (int p = 1; p <= 12; ++p)
        for (int rho = 1; rho <= 12; ++rho) {
            QCOMPARE(dims::polynomial(p, rho), pascal[p + rho][rho] - 1);
            if (2 * p + rho < 30)
                QCOMPARE(dims::sparseFourier(p, rho), pascal[2 * p + rho][rho] - 1);
        }
    QCOMPARE(dims::fourier(3, 3), std::uint64_t(7 * 7 * 7 - 1));
    QCOMPARE(dims::fourier(1, 12), std::uint64_t(24));
}

void BasisDimensionsTest::gaussianSizeIsDegree() {
    const auto basis = kwtest::core_bases::create("gaussian", 6, json{{"degree", 4}});
    QCOMPARE(basis->size(), Index(4));
    QCOMPARE(basis->liftedSize(), Index(4));
    QCOMPARE(kwtest::core_bases::dimension("gaussian", 6, json{{"degree", 4}}), std::uint64_t(4));
    QVERIFY(!basis->containsLinearTerms());
}

void BasisDimensionsTest::binomialSaturates() {
    QCOMPARE(dims::binomial(5, 7), std::uint64_t(0));
    QCOMPARE(dims::binomial(60, 30), std::uint64_t(118264581564861424ULL));
    QCOMPARE(dims::binomial(200, 100), dims::saturated);
    QCOMPARE(dims::polynomial(400, 200), dims::saturated);
    QCOMPARE(dims::fourier(100, 12), dims::saturated);
    QCOMPARE(dims::add(dims::saturated, 1), dims::saturated);
    QCOMPARE(dims::mul(dims::saturated, 2), dims::saturated);
}

void BasisDimensionsTest::absurdBasesAreRefused() {
    // Each of these would need from 10^8 functions to beyond 2^64: refused at once (the test
    // would run out of memory or time if anything were enumerated first).
    QVERIFY_THROWS_EXCEPTION(RefusedError,
                             (void)kwtest::core_bases::create("fourier", 12, json{{"degree", 2}}));
    QVERIFY_THROWS_EXCEPTION(RefusedError,
                             (void)kwtest::core_bases::create("fourier", 100, json{{"degree", 12}}));
    QVERIFY_THROWS_EXCEPTION(RefusedError,
                             (void)kwtest::core_bases::create("monomial", 400, json{{"degree", 12}}));
    QVERIFY_THROWS_EXCEPTION(
        RefusedError, (void)kwtest::core_bases::create("sparse-fourier", 60, json{{"degree", 12}}));
    try {
        (void)kwtest::core_bases::create("hermite", 400, json{{"degree", 12}});
        QFAIL("no RefusedError");
    } catch (const RefusedError& e) {
        QVERIFY2(std::string(e.what()).find("basis 'hermite'") != std::string::npos, e.what());
        QVERIFY2(std::string(e.what()).find("p = 400") != std::string::npos, e.what());
    }
    // The closed form itself is still answered (saturating) without building anything.
    QCOMPARE(kwtest::core_bases::dimension("monomial", 400, json{{"degree", 12}}),
             dims::polynomial(400, 12));
}

void BasisDimensionsTest::graded_order() {
    std::vector<std::vector<int>> seen;
    forEachGradedMultiIndex(3, 1, 2, [&](const std::vector<int>& s) { seen.push_back(s); });
    const std::vector<std::vector<int>> expected{{1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                                                 {2, 0, 0}, {1, 1, 0}, {1, 0, 1},
                                                 {0, 2, 0}, {0, 1, 1}, {0, 0, 2}};
    QVERIFY(seen == expected);
    // Larger sets: no repeats, every |s| in range, the count of the closed form.
    std::set<std::vector<int>> distinct;
    std::size_t count = 0;
    forEachGradedMultiIndex(5, 1, 4, [&](const std::vector<int>& s) {
        int total = 0;
        for (int x : s)
            total += x;
        QVERIFY(total >= 1 && total <= 4);
        distinct.insert(s);
        ++count;
    });
    QCOMPARE(std::uint64_t(count), dims::polynomial(5, 4));
    QCOMPARE(distinct.size(), count);
}

void BasisDimensionsTest::badParametersNameTheParameter_data() {
    QTest::addColumn<QString>("id");
    QTest::addColumn<QString>("params");
    QTest::addColumn<QString>("message");
    QTest::newRow("missing degree") << "monomial"
                                    << "{}"
                                    << "parameter 'degree' is missing";
    QTest::newRow("degree 0") << "hermite"
                              << R"({"degree":0})"
                              << "parameter 'degree' must be in";
    QTest::newRow("degree 13") << "fourier"
                               << R"({"degree":13})"
                               << "[1, 12], got 13";
    QTest::newRow("degree 2.5") << "sparse-fourier"
                                << R"({"degree":2.5})"
                                << "parameter 'degree' must be an integer";
    QTest::newRow("degree text") << "monomial"
                                 << R"({"degree":"2"})"
                                 << "parameter 'degree' must be an integer";
    QTest::newRow("sigma -1") << "gaussian"
                              << R"({"degree":2,"sigma":-1})"
                              << "basis 'gaussian': parameter 'sigma' must be > 0, got -1";
    QTest::newRow("sigma 0") << "gaussian"
                             << R"({"degree":2,"sigma":0})"
                             << "parameter 'sigma' must be > 0";
    QTest::newRow("seed -3") << "gaussian"
                             << R"({"degree":2,"seed":-3})"
                             << "parameter 'seed' must be >= 0";
    QTest::newRow("not an object") << "monomial"
                                   << "[2]"
                                   << "parameters must be a JSON object";
    QTest::newRow("unknown id") << "chebyshev"
                                << R"({"degree":2})"
                                << "unknown basis 'chebyshev'";
}

void BasisDimensionsTest::badParametersNameTheParameter() {
    QFETCH(QString, id);
    QFETCH(QString, params);
    QFETCH(QString, message);
    const json parsed = json::parse(params.toStdString());
    for (int attempt = 0; attempt < 2; ++attempt) {
        try {
            if (attempt == 0)
                (void)kwtest::core_bases::create(id.toStdString(), 3, parsed);
            else
                (void)kwtest::core_bases::dimension(id.toStdString(), 3, parsed);
            QFAIL("no InputError");
        } catch (const InputError& e) {
            QVERIFY2(QString::fromStdString(e.what()).contains(message), e.what());
        }
    }
    QVERIFY_THROWS_EXCEPTION(InputError,
                             (void)kwtest::core_bases::create("monomial", 0, json{{"degree", 2}}));
}

QTEST_GUILESS_MAIN(BasisDimensionsTest)
#include "BasisDimensionsTest.moc"
