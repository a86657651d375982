// koopman-cli analyze end to end (QProcess on the built binary): the eigenvalues and the
// frequency response it prints are reproduced to 1e-8 from the saved MODEL.json alone, read
// from disk by this test (its own JSON parsing, dense (zI − A)⁻¹B solves, Eigen's complex
// Schur eigenvalues and, for the SSM, the eigen-decomposition route); the horizon curve's
// h = 1 is fit's one-step NRMSE; the residual band is 2.58 / sqrt(N); bad input is one line.
#include "TestSupport.h"

#include "registry/PluginRegistry.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <nlohmann/json.hpp>

#include <cmath>
#include <complex>
#include <fstream>

namespace {

using Complex = std::complex<double>;
using Eigen::MatrixXd;
constexpr double kPi = 3.14159265358979323846;

struct CliResult {
    int exitCode = -1;
    QString out;
    QString err;
};

QString sessionDir() {
    return QString::fromStdString(
        (kwtest::dataDir() / "conformance" / "pendulum-session").string());
}

CliResult runCli(QStringList arguments) {
    arguments << QStringLiteral("--plugin-dir") << QStringLiteral(KW_PLUGIN_DIR);
    QProcess p;
    p.start(QStringLiteral(KW_BIN_DIR) + QStringLiteral("/koopman-cli"), arguments);
    if (!p.waitForFinished(240000))
        p.kill();
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1,
            QString::fromUtf8(p.readAllStandardOutput()),
            QString::fromUtf8(p.readAllStandardError())};
}

nlohmann::json parse(const QString& text) {
    return nlohmann::json::parse(text.toStdString());
}

nlohmann::json readFile(const QString& path) {
    std::ifstream in(path.toStdString());
    return nlohmann::json::parse(in);
}

/// {rows, cols, data (row-major)} as CONTRACT.md's MODEL.json stores a matrix.
MatrixXd matrixOf(const nlohmann::json& j) {
    const auto rows = j.at("rows").get<Eigen::Index>(), cols = j.at("cols").get<Eigen::Index>();
    MatrixXd m(rows, cols);
    for (Eigen::Index r = 0; r < rows; ++r)
        for (Eigen::Index c = 0; c < cols; ++c)
            m(r, c) = j.at("data").at(std::size_t(r * cols + c)).get<double>();
    return m;
}

struct SavedSystem {
    MatrixXd a, b, c, d;
    std::vector<double> inHalf, outHalf;
};

SavedSystem systemOf(const nlohmann::json& saved) {
    SavedSystem s;
    const nlohmann::json& m = saved.at("model");
    s.a = matrixOf(m.at("A"));
    s.b = matrixOf(m.at("B"));
    s.c = matrixOf(m.at("C"));
    s.d = m.contains("D") ? matrixOf(m.at("D")) : MatrixXd::Zero(s.c.rows(), s.b.cols());
    for (const auto& ch : saved.at("scaling").at("inputs"))
        s.inHalf.push_back(ch.at("half").get<double>());
    for (const auto& ch : saved.at("scaling").at("outputs"))
        s.outHalf.push_back(ch.at("half").get<double>());
    return s;
}

Eigen::MatrixXcd directResponse(const SavedSystem& s, Complex z) {
    Eigen::MatrixXcd m = -s.a.cast<Complex>();
    m.diagonal().array() += z;
    return s.c.cast<Complex>() * m.partialPivLu().solve(s.b.cast<Complex>()) + s.d.cast<Complex>();
}

Eigen::MatrixXcd eigenRouteResponse(const SavedSystem& s, Complex z) {
    Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(s.a.cast<Complex>());
    const Eigen::MatrixXcd v = es.eigenvectors();
    const Eigen::VectorXcd inv = (z - es.eigenvalues().array()).inverse();
    return s.c.cast<Complex>() * v * inv.asDiagonal() *
               v.partialPivLu().solve(s.b.cast<Complex>()) +
           s.d.cast<Complex>();
}

/// Every reported eigenvalue is one of A's: the smallest singular value of λI − A is at
/// roundoff level (a backward-error check that holds for defective eigenvalues too), the list
/// has N entries summing to trace(A), sorted by modulus; the simple, well-separated ones
/// equal Eigen's complex Schur eigenvalues to 1e-8.
void checkEigenvalues(const nlohmann::json& reported, const MatrixXd& a) {
    const Eigen::Index n = a.rows();
    QCOMPARE(Eigen::Index(reported.size()), n);
    std::vector<Complex> ev;
    Complex sum = 0.0;
    for (const auto& pair : reported) {
        ev.emplace_back(pair.at(0).get<double>(), pair.at(1).get<double>());
        sum += ev.back();
    }
    const double norm = std::max(1.0, a.norm());
    QVERIFY2(std::abs(sum - a.trace()) < 1e-8 * norm,
             qPrintable(QString("sum %1 trace %2").arg(sum.real()).arg(a.trace())));
    for (std::size_t i = 0; i < ev.size(); ++i) {
        if (i > 0)
            QVERIFY(std::abs(ev[i - 1]) >= std::abs(ev[i]) - 1e-15);
        Eigen::MatrixXcd shifted = -a.cast<Complex>();
        shifted.diagonal().array() += ev[i];
        Eigen::JacobiSVD<Eigen::MatrixXcd> svd(shifted);
        QVERIFY2(svd.singularValues()(n - 1) < 1e-8 * norm,
                 qPrintable(QString("lambda %1 %2: sigma_min %3")
                                .arg(ev[i].real())
                                .arg(ev[i].imag())
                                .arg(svd.singularValues()(n - 1))));
    }
    Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(a.cast<Complex>(), false);
    const Eigen::VectorXcd other = es.eigenvalues();
    int compared = 0;
    for (Eigen::Index k = 0; k < n; ++k) {
        double separation = INFINITY;
        for (Eigen::Index l = 0; l < n; ++l)
            if (l != k)
                separation = std::min(separation, std::abs(other(k) - other(l)));
        if (separation < 1e-3)
            continue; // a cluster (the KLM's exact shift rows): the backward check covers it
        double nearest = INFINITY;
        for (const Complex& l : ev)
            nearest = std::min(nearest, std::abs(l - other(k)));
        QVERIFY2(nearest < 1e-8 * std::max(1.0, std::abs(other(k))),
                 qPrintable(QString("eigenvalue %1 %2 off by %3")
                                .arg(other(k).real())
                                .arg(other(k).imag())
                                .arg(nearest)));
        ++compared;
    }
    QVERIFY(compared > 0);
}

/// magnitude · e^{j·phase} of the analysis equals C (zI − A)⁻¹ B + D with the scaling undone,
/// to 1e-8 relative, at every frequency; with `eigenRoute` also by the eigen-decomposition.
void checkFrequencyResponse(const nlohmann::json& fr, const SavedSystem& s, double ts,
                            bool eigenRoute) {
    const auto f = fr.at("frequency_hz").get<std::vector<double>>();
    QVERIFY(!f.empty());
    for (std::size_t k = 0; k < f.size(); ++k) {
        const Complex z = std::polar(1.0, 2.0 * kPi * f[k] * ts);
        const Eigen::MatrixXcd direct = directResponse(s, z);
        const Eigen::MatrixXcd eig = eigenRoute ? eigenRouteResponse(s, z) : direct;
        for (Eigen::Index j = 0; j < s.c.rows(); ++j)
            for (Eigen::Index i = 0; i < s.b.cols(); ++i) {
                const double unit = s.outHalf[std::size_t(j)] / s.inHalf[std::size_t(i)];
                const double mag = fr["magnitude"][std::size_t(j)][std::size_t(i)][k].get<double>();
                const double phase =
                    fr["phase_deg"][std::size_t(j)][std::size_t(i)][k].get<double>();
                const Complex reported = std::polar(mag, phase * kPi / 180.0);
                for (const Complex expected : {direct(j, i) * unit, eig(j, i) * unit}) {
                    const double tol = 1e-8 * std::max(1.0, std::abs(expected));
                    QVERIFY2(std::abs(reported - expected) < tol,
                             qPrintable(QString("f %1 Hz, output %2 input %3: %4 vs %5")
                                            .arg(f[k])
                                            .arg(j)
                                            .arg(i)
                                            .arg(std::abs(reported))
                                            .arg(std::abs(expected))));
                }
            }
    }
}

} // namespace

class AnalyzeCliTest : public QObject {
    Q_OBJECT

    QTemporaryDir dir_;

    bool pluginsBuilt() const {
        kw::PluginRegistry reg({QStringLiteral(KW_PLUGIN_DIR)});
        reg.load();
        return reg.basis("monomial") && reg.model("linear") && reg.model("ssm") &&
               reg.model("nonlinear");
    }

    QString fitAndSave(const QString& name, QStringList options, nlohmann::json* fitJson) {
        const QString path = dir_.filePath(name);
        QStringList args{QStringLiteral("fit"), sessionDir()};
        args << options << QStringLiteral("--horizon") << QStringLiteral("1")
             << QStringLiteral("--save") << path << QStringLiteral("--json");
        const CliResult r = runCli(args);
        if (r.exitCode != 0)
            qWarning("%s", qPrintable(r.err));
        *fitJson = r.exitCode == 0 ? parse(r.out) : nlohmann::json();
        return path;
    }

    void checkModel(const QString& name, const QStringList& fitOptions, bool eigenRoute) {
        nlohmann::json fit;
        const QString model = fitAndSave(name, fitOptions, &fit);
        QVERIFY(fit.is_object());
        const CliResult r =
            runCli({QStringLiteral("analyze"), model, QStringLiteral("--session"), sessionDir(),
                    QStringLiteral("--horizon"), QStringLiteral("6"), QStringLiteral("--json")});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const nlohmann::json a = parse(r.out);
        const nlohmann::json saved = readFile(model);
        const SavedSystem s = systemOf(saved);
        QCOMPARE(a["sample_time"].get<double>(), 0.05);
        QCOMPARE(a["sample_time_source"].get<std::string>(), std::string("session"));
        checkEigenvalues(a["eigenvalues"], s.a);
        double radius = 0.0;
        for (const auto& pair : a["eigenvalues"])
            radius = std::max(radius, std::hypot(pair[0].get<double>(), pair[1].get<double>()));
        QCOMPARE(a["spectral_radius"].get<double>(), radius);
        const auto& fr = a["frequency_response"];
        QCOMPARE(fr["frequency_hz"].size(), std::size_t(200));
        QCOMPARE(fr["frequency_hz"].back().get<double>(), 10.0); // Nyquist of Ts = 0.05 s
        checkFrequencyResponse(fr, s, 0.05, eigenRoute);

        // The horizon curve starts at fit's one-step (h = 1) test NRMSE.
        QCOMPARE(a["horizon"]["parts"].get<std::string>(), std::string("test"));
        QCOMPARE(a["horizon"]["nrmse"].size(), std::size_t(6));
        const double oneStep = fit["test"]["h_step"]["nrmse"].get<double>();
        QVERIFY2(std::abs(a["horizon"]["nrmse"][0].get<double>() - oneStep) <= 1e-12 * oneStep,
                 qPrintable(
                     QString("%1 vs %2").arg(a["horizon"]["nrmse"][0].get<double>()).arg(oneStep)));
        // The residuals are the one-step predictions' on the same samples; the 99 % band.
        const auto& res = a["residuals"];
        const long long samples = res["samples"].get<long long>();
        QCOMPARE(samples, fit["test"]["h_step"]["samples"].get<long long>());
        QVERIFY(std::abs(res["band"].get<double>() - 2.58 / std::sqrt(double(samples))) < 1e-15);
        QCOMPARE(res["lags"].size(), std::size_t(26));
        QCOMPARE(res["autocorrelation"].size(), std::size_t(1));
        QVERIFY(std::abs(res["autocorrelation"][0][0].get<double>() - 1.0) < 1e-12);
        QCOMPARE(res["cross_correlation"][0].size(), std::size_t(2));
    }

private slots:
    void initTestCase() {
        if (!QFile::exists(QStringLiteral(KW_BIN_DIR) + QStringLiteral("/koopman-cli")))
            QSKIP("koopman-cli is not built");
        if (!pluginsBuilt())
            QSKIP("the monomial basis and the linear/ssm/nonlinear model plugins are not built");
        QVERIFY(dir_.isValid());
    }

    void klmFromDiskIsReproduced() {
        checkModel(QStringLiteral("klm.json"),
                   {QStringLiteral("--model"), QStringLiteral("linear"), QStringLiteral("--basis"),
                    QStringLiteral("monomial"), QStringLiteral("--degree"), QStringLiteral("2")},
                   false);
    }

    void ssmFromDiskIsReproducedByTwoRoutes() {
        checkModel(QStringLiteral("ssm.json"),
                   {QStringLiteral("--model"), QStringLiteral("ssm"), QStringLiteral("--order"),
                    QStringLiteral("3")},
                   true);
    }

    void knmSaysItHasNoStateMatrix() {
        nlohmann::json fit;
        const QString model = fitAndSave(QStringLiteral("knm.json"),
                                         {QStringLiteral("--model"), QStringLiteral("nonlinear"),
                                          QStringLiteral("--basis"), QStringLiteral("monomial"),
                                          QStringLiteral("--degree"), QStringLiteral("2")},
                                         &fit);
        const CliResult json = runCli({QStringLiteral("analyze"), model, QStringLiteral("--json")});
        QVERIFY2(json.exitCode == 0, qPrintable(json.err));
        const nlohmann::json a = parse(json.out);
        QVERIFY(a["eigenvalues"].is_null() && a["frequency_response"].is_null());
        QVERIFY(a["note"].get<std::string>().find("no state matrix") != std::string::npos);
        // Saved with the session's Ts, so no --session is needed for Hz.
        QCOMPARE(a["sample_time_source"].get<std::string>(), std::string("model"));
        const CliResult text = runCli({QStringLiteral("analyze"), model});
        QCOMPARE(text.exitCode, 0);
        // Said once, as a sentence (it used to read "No state matrix: no state matrix: …").
        QVERIFY2(text.out.contains(QStringLiteral("\nThe KNM re-lifts")), qPrintable(text.out));
        QCOMPARE(text.out.count(QStringLiteral("no state matrix"), Qt::CaseInsensitive), 1);
    }

    void customGridAndBadInput() {
        nlohmann::json fit;
        const QString model = fitAndSave(QStringLiteral("ssm2.json"),
                                         {QStringLiteral("--model"), QStringLiteral("ssm"),
                                          QStringLiteral("--order"), QStringLiteral("2")},
                                         &fit);
        const CliResult r =
            runCli({QStringLiteral("analyze"), model, QStringLiteral("--freq-range"),
                    QStringLiteral("0.1:1:3"), QStringLiteral("--json")});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const auto f =
            parse(r.out)["frequency_response"]["frequency_hz"].get<std::vector<double>>();
        QCOMPARE(f.size(), std::size_t(3));
        QVERIFY(std::abs(f[1] - std::sqrt(0.1)) < 1e-12);
        for (const QString& bad : {QStringLiteral("1:0.1:3"), QStringLiteral("0:1:3"),
                                   QStringLiteral("0.1:1"), QStringLiteral("0.1:20:5")}) {
            const CliResult e =
                runCli({QStringLiteral("analyze"), model, QStringLiteral("--freq-range"), bad});
            QVERIFY2(e.exitCode != 0, qPrintable(bad));
            QCOMPARE(e.err.trimmed().count(QLatin1Char('\n')), 0);
            QVERIFY2(e.err.contains(QStringLiteral("--freq-range")), qPrintable(e.err));
        }
        const CliResult missing =
            runCli({QStringLiteral("analyze"), dir_.filePath(QStringLiteral("none.json"))});
        QVERIFY(missing.exitCode != 0);
        QVERIFY(missing.err.contains(QStringLiteral("none.json")));
    }
};

QTEST_GUILESS_MAIN(AnalyzeCliTest)
#include "AnalyzeCliTest.moc"
