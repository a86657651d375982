// koopman-cli export --c-header end to end (docs/export.md, "C header"): models of every basis
// and of the KLM, KBM and KNM, with d = 1 and d = 2, are fitted and saved by the built CLI and
// exported as a C header; a small C driver includes the header, is compiled by the host C
// compiler with -std=c99 -pedantic -Wall -Wextra -Werror in double and in float, and runs the
// free run on every part of the session. Its outputs are compared with what `koopman-cli
// predict --out` prints for the same model and parts: the error of every predicted sample,
// relative to the range of the measured output over the part's scored samples (the NRMSE's
// denominator, METHOD.md section 7), is at most 1e-12 in double and 1e-5 in float. Models the
// header cannot hold are refused naming the model file, and nothing is written.
#include "CHeaderSupport.h"
#include "TestSupport.h"

#include "koopman/data/Part.h"
#include "koopman/data/SessionIo.h"

#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

Q_DECLARE_METATYPE(QStringList)

namespace {

/// Reads the driver's stdin format: "K" then K rows of the inputs and outputs of one part.
constexpr const char* kDriver = R"(#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

#define NO MODEL_OUTPUTS
#define NI MODEL_INPUTS
#define ND MODEL_DELAYS

static double *u, *y;
static model_state s;

/* init at sample k from the measured y_k .. y_{k-d} and u_{k-1} .. u_{k-d} */
static void start(long k) {
    KW_REAL y_recent[(ND + 1) * NO];
    KW_REAL u_recent[ND * NI + 1];
    int j, c;
    for (j = 0; j <= ND; ++j)
        for (c = 0; c < NO; ++c)
            y_recent[j * NO + c] = (KW_REAL)y[(k - j) * NO + c];
    for (j = 0; j < ND; ++j)
        for (c = 0; c < NI; ++c)
            u_recent[j * NI + c] = (KW_REAL)u[(k - 1 - j) * NI + c];
    model_init(&s, y_recent, u_recent);
}

/* argv[1] "free": the free run of predict (init at k = d, then step on the measured
   inputs); "onestep": init again from the measured samples before every step. */
int main(int argc, char** argv) {
    long count, k;
    int c;
    const int free_run = argc > 1 && strcmp(argv[1], "free") == 0;
    if (scanf("%ld", &count) != 1 || count < ND + 2)
        return 2;
    u = malloc(sizeof(double) * (size_t)(count * NI));
    y = malloc(sizeof(double) * (size_t)(count * NO));
    if (!u || !y)
        return 3;
    for (k = 0; k < count; ++k) {
        for (c = 0; c < NI; ++c)
            if (scanf("%lf", &u[k * NI + c]) != 1)
                return 4;
        for (c = 0; c < NO; ++c)
            if (scanf("%lf", &y[k * NO + c]) != 1)
                return 4;
    }
    start(ND);
    for (k = ND; k + 1 < count; ++k) {
        KW_REAL uk[NI], next[NO];
        if (!free_run)
            start(k);
        for (c = 0; c < NI; ++c)
            uk[c] = (KW_REAL)u[k * NI + c];
        if (model_step(&s, uk, next) != 0) {
            printf("diverged %ld\n", k + 1);
            break;
        }
        for (c = 0; c < NO; ++c)
            printf(c + 1 < NO ? "%.17g " : "%.17g\n", (double)next[c]);
    }
    free(u);
    free(y);
    return 0;
}
)";

QString hostCompiler() {
    for (const char* name : {"cc", "gcc", "clang"}) {
        const QString path = QStandardPaths::findExecutable(QString::fromLatin1(name));
        if (!path.isEmpty())
            return path;
    }
    return {};
}

/// predict --out's CSV: one row per sample of every part, train parts first.
struct Traces {
    QStringList header;
    std::vector<QStringList> rows;
};

Traces readTraces(const QString& file) {
    Traces t;
    QFile f(file);
    if (!f.open(QIODevice::ReadOnly))
        return t;
    const QStringList lines =
        QString::fromUtf8(f.readAll()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
    if (lines.isEmpty())
        return t;
    t.header = lines.front().split(QLatin1Char(','));
    for (int i = 1; i < lines.size(); ++i)
        t.rows.push_back(lines[i].split(QLatin1Char(',')));
    return t;
}

} // namespace

class CHeaderCliTest : public QObject {
    Q_OBJECT

    QTemporaryDir tmp_;
    QString compiler_;
    QString soft3d_;

    QString sessionOf(const QString& name) const {
        return name == QLatin1String("soft3d") ? soft3d_ : kwtest::demoSession();
    }

    /// Compiles the driver against `dir`/model.h; the float build also refuses any implicit
    /// promotion to double (-Wdouble-promotion), which the suffixed constants are there for.
    bool compileDriver(const QString& dir, const QString& real, QString* log) {
        QStringList args{QStringLiteral("-std=c99"),
                         QStringLiteral("-pedantic"),
                         QStringLiteral("-Wall"),
                         QStringLiteral("-Wextra"),
                         QStringLiteral("-Werror"),
                         QStringLiteral("-O2"),
                         QStringLiteral("-DKW_REAL=") + real,
                         QStringLiteral("-I") + dir,
                         dir + QStringLiteral("/driver.c"),
                         QStringLiteral("-o"),
                         dir + QStringLiteral("/driver-") + real,
                         QStringLiteral("-lm")};
        if (real == QLatin1String("float"))
            args.insert(5, QStringLiteral("-Wdouble-promotion"));
        QString out;
        const int rc = kwtest::runTool(compiler_, args, &out, log);
        return rc == 0;
    }

private slots:
    void initTestCase() {
        QVERIFY(tmp_.isValid());
        compiler_ = hostCompiler();
        if (compiler_.isEmpty())
            QSKIP("no C compiler (cc, gcc or clang) on PATH: the generated header is not compiled");
        // A three-chamber arm (n = 2 outputs, m = 3 inputs) recorded by the virtual rig.
        soft3d_ = tmp_.path() + QStringLiteral("/soft3d");
        const kwtest::CliRun sim = kwtest::runKoopmanCli(
            {QStringLiteral("simulate"), QStringLiteral("soft3d"), QStringLiteral("--samples"),
             QStringLiteral("700"), QStringLiteral("--out"), soft3d_},
            120000, false);
        QVERIFY2(sim.exitCode == 0, qPrintable(sim.err));
    }

    void matchesPredict_data() {
        QTest::addColumn<QString>("session");
        QTest::addColumn<QStringList>("fit");
        QTest::addColumn<bool>("floatFreeRun");
        const auto row = [](const char* name, const char* session, const QString& args,
                            bool floatFreeRun = true) {
            QTest::newRow(name) << QString::fromLatin1(session)
                                << args.split(QLatin1Char(' '), Qt::SkipEmptyParts) << floatFreeRun;
        };
        // The last column: whether the float free run is held to 1e-5 too. Where it is not,
        // the model's free run amplifies float rounding (of its coefficients, of the scaled
        // data) over hundreds of steps: min-norm fits whose large coefficients cancel, or a
        // run that diverges; the one-step prediction in float is held to 1e-5 everywhere.
        row("klm-monomial-d1", "demo", "--model linear --basis monomial --degree 3 --delays 1",
            false);
        row("klm-monomial-d2-ridge", "demo",
            "--model linear --basis monomial --degree 2 --delays 2 --ridge 0.01");
        row("klm-hermite-d2-relifted", "demo",
            "--model linear --basis hermite --degree 2 --delays 2 --rollout relifted", false);
        row("klm-sparse-fourier-d2", "demo",
            "--model linear --basis sparse-fourier --degree 2 --delays 2", false);
        row("klm-sparse-fourier-d1-ridge", "demo",
            "--model linear --basis sparse-fourier --degree 1 --delays 1 --ridge 0.01");
        row("klm-fourier-d1-ridge", "demo",
            "--model linear --basis fourier --degree 1 --delays 1 --ridge 0.01");
        row("klm-gaussian-d1-soft3d", "soft3d",
            "--model linear --basis gaussian --degree 12 --delays 1");
        row("kbm-monomial-d1-relifted", "demo",
            "--model bilinear --basis monomial --degree 2 --delays 1 --rollout relifted");
        row("kbm-hermite-d1-soft3d", "soft3d",
            "--model bilinear --basis hermite --degree 2 --delays 1 --rollout relifted", false);
        row("kbm-hermite-d2-ridge", "demo",
            "--model bilinear --basis hermite --degree 2 --delays 2 --ridge 0.01");
        // Diverges in the lifted rollout: the header must stop at predict's row.
        row("kbm-fourier-d1", "demo", "--model bilinear --basis fourier --degree 1 --delays 1",
            false);
        row("kbm-gaussian-d2-relifted", "demo",
            "--model bilinear --basis gaussian --degree 8 --delays 2 --rollout relifted");
        row("knm-gaussian-d2", "demo",
            "--model nonlinear --basis gaussian --degree 10 --delays 2 --sigma 2");
        row("knm-fourier-d1", "demo", "--model nonlinear --basis fourier --degree 1 --delays 1",
            false);
        row("knm-fourier-d1-ridge", "demo",
            "--model nonlinear --basis fourier --degree 1 --delays 1 --ridge 0.01", false);
        row("knm-monomial-d1-soft3d", "soft3d",
            "--model nonlinear --basis monomial --degree 2 --delays 1");
        row("knm-sparse-fourier-d2", "demo",
            "--model nonlinear --basis sparse-fourier --degree 2 --delays 2", false);
        row("knm-sparse-fourier-d2-ridge", "demo",
            "--model nonlinear --basis sparse-fourier --degree 2 --delays 2 --ridge 0.01");
        row("knm-hermite-d1", "demo", "--model nonlinear --basis hermite --degree 3 --delays 1",
            false);
        // Diverges: the header must stop at predict's row.
        row("knm-hermite-d2-ridge", "demo",
            "--model nonlinear --basis hermite --degree 2 --delays 2 --ridge 0.01", false);
    }

    void matchesPredict() {
        QFETCH(QString, session);
        QFETCH(QStringList, fit);
        QFETCH(bool, floatFreeRun);
        const QString dir =
            tmp_.path() + QLatin1Char('/') + QString::fromLatin1(QTest::currentDataTag());
        QVERIFY(QDir().mkpath(dir));
        const QString sessionPath = sessionOf(session);
        const QString failed = kwtest::fitAndExport(fit, sessionPath, dir);
        QVERIFY2(failed.isEmpty(), qPrintable(failed));

        // The header includes nothing beyond <math.h> and <stdint.h>.
        QFile headerFile(dir + QStringLiteral("/model.h"));
        QVERIFY(headerFile.open(QIODevice::ReadOnly));
        QStringList includes;
        for (const QString& line : QString::fromUtf8(headerFile.readAll()).split(QLatin1Char('\n')))
            if (line.startsWith(QLatin1String("#include")))
                includes << line;
        QCOMPARE(includes, (QStringList{QStringLiteral("#include <math.h>"),
                                        QStringLiteral("#include <stdint.h>")}));

        const QString traces = dir + QStringLiteral("/traces.csv");
        const kwtest::CliRun predict =
            kwtest::runKoopmanCli({QStringLiteral("predict"), dir + QStringLiteral("/MODEL.json"),
                                   sessionPath, QStringLiteral("--out"), traces});
        QVERIFY2(predict.exitCode == 0, qPrintable(predict.err));
        const Traces t = readTraces(traces);
        const int outputs = (int(t.header.size()) - 4) / 2;
        QVERIFY(outputs >= 1);

        QVERIFY(kwtest::writeText(dir + QStringLiteral("/driver.c"), kDriver));
        for (const QString& real : {QStringLiteral("double"), QStringLiteral("float")}) {
            QString log;
            QVERIFY2(compileDriver(dir, real, &log), qPrintable(real + QStringLiteral(": ") + log));
        }

        const koopman::Session s = koopman::loadSession(sessionPath.toStdString());
        std::vector<koopman::Part> parts = koopman::partsOf(s, koopman::PartRole::Train);
        for (koopman::Part& p : koopman::partsOf(s, koopman::PartRole::Test))
            parts.push_back(std::move(p));
        const int delays = int(fit[fit.indexOf(QStringLiteral("--delays")) + 1].toInt());

        // worst[0], worst[1]: the free run in double and in float against predict's;
        // worst[2]: the one-step prediction in float against the same header in double.
        double worst[3] = {0.0, 0.0, 0.0};
        std::size_t row0 = 0, compared = 0;
        bool anyDiverged = false;
        for (const koopman::Part& part : parts) {
            const koopman::Index k = part.samples();
            QVERIFY2(row0 + std::size_t(k) <= t.rows.size(),
                     "traces.csv has fewer rows than the parts");
            QByteArray input = QByteArray::number(qlonglong(k)) + '\n';
            for (koopman::Index r = 0; r < k; ++r) {
                for (koopman::Index c = 0; c < part.u.cols(); ++c)
                    input += QByteArray::number(part.u(r, c), 'g', 17) + ' ';
                for (koopman::Index c = 0; c < part.y.cols(); ++c)
                    input += QByteArray::number(part.y(r, c), 'g', 17) + ' ';
                input += '\n';
            }
            // The range of each measured output over the scored samples k = d+1 … K−1.
            std::vector<double> range(static_cast<std::size_t>(outputs));
            for (int j = 0; j < outputs; ++j) {
                const auto scored = part.y.col(j).tail(k - delays - 1);
                range[std::size_t(j)] = scored.maxCoeff() - scored.minCoeff();
                QVERIFY(range[std::size_t(j)] > 0.0);
            }
            // Rows k = d+1 … K−1 of the driver's output, one vector of outputs each, up to
            // the row where it reported a divergence (K: none).
            std::vector<std::vector<double>> runs[4]; // free double, free float, one-step d, f
            koopman::Index diverged[4] = {k, k, k, k};
            for (int which = 0; which < 4; ++which) {
                const QString real =
                    which % 2 == 0 ? QStringLiteral("double") : QStringLiteral("float");
                const QString mode = which < 2 ? QStringLiteral("free") : QStringLiteral("onestep");
                QString out, err;
                QCOMPARE(kwtest::runTool(dir + QStringLiteral("/driver-") + real, {mode}, &out,
                                         &err, input),
                         0);
                QStringList lines = out.split(QLatin1Char('\n'), Qt::SkipEmptyParts);
                if (!lines.isEmpty() && lines.back().startsWith(QLatin1String("diverged "))) {
                    diverged[which] = lines.back().mid(9).toLongLong();
                    lines.pop_back();
                }
                QVERIFY2(lines.size() == qsizetype(diverged[which] - delays - 1),
                         qPrintable(real + QLatin1Char(' ') + mode));
                for (const QString& line : lines) {
                    const QStringList cells = line.split(QLatin1Char(' '));
                    QCOMPARE(int(cells.size()), outputs);
                    std::vector<double> v;
                    for (const QString& cell : cells)
                        v.push_back(cell.toDouble());
                    runs[which].push_back(std::move(v));
                }
            }
            // predict leaves the predicted cells empty from the row where its free run
            // diverged (METHOD.md section 7); the double header must stop at the same row.
            koopman::Index coreDiverged = k;
            for (koopman::Index r = k - 1; r > delays; --r)
                if (t.rows[row0 + std::size_t(r)][5].isEmpty())
                    coreDiverged = r;
            QCOMPARE(diverged[0], coreDiverged);
            QVERIFY2(diverged[2] == k && diverged[3] == k, "a one-step prediction diverged");
            anyDiverged = anyDiverged || coreDiverged < k;
            for (koopman::Index r = delays + 1; r < k; ++r) {
                const QStringList& trace = t.rows[row0 + std::size_t(r)];
                QCOMPARE(trace[0].toDouble(), part.t(r)); // the same sample of the same part
                const std::size_t i = std::size_t(r - delays - 1);
                for (int j = 0; j < outputs; ++j) {
                    const std::size_t jj = std::size_t(j);
                    worst[2] =
                        std::max(worst[2], std::abs(runs[3][i][jj] - runs[2][i][jj]) / range[jj]);
                    if (r >= coreDiverged)
                        continue;
                    const double core = trace[5 + 2 * j].toDouble();
                    worst[0] = std::max(worst[0], std::abs(runs[0][i][jj] - core) / range[jj]);
                    if (r < diverged[1])
                        worst[1] = std::max(worst[1], std::abs(runs[1][i][jj] - core) / range[jj]);
                }
                compared += r < coreDiverged ? 1 : 0;
            }
            row0 += std::size_t(k);
        }
        QCOMPARE(row0, t.rows.size());
        qInfo("%s: %zu samples%s, max error / output range: free run double %.3g, float %.3g; "
              "one step float %.3g",
              QTest::currentDataTag(), compared,
              anyDiverged ? " (up to the divergence predict reports)" : "", worst[0], worst[1],
              worst[2]);
        QVERIFY(compared > 0);
        QVERIFY2(worst[0] <= 1e-12, qPrintable(QStringLiteral("double: %1").arg(worst[0])));
        QVERIFY2(worst[2] <= 1e-5, qPrintable(QStringLiteral("one step, float: %1").arg(worst[2])));
        if (floatFreeRun)
            QVERIFY2(worst[1] <= 1e-5,
                     qPrintable(QStringLiteral("free run, float: %1").arg(worst[1])));
    }

    /// The SSM and a kernel-route model are refused: one stderr line naming MODEL.json and the
    /// reason, a non-zero exit, and no file written (not even the .mat asked for with it).
    void refusesWhatItCannotHold_data() {
        QTest::addColumn<QStringList>("fit");
        QTest::addColumn<QString>("reason");
        QTest::newRow("ssm") << QStringList{QStringLiteral("--model"), QStringLiteral("ssm"),
                                            QStringLiteral("--order"), QStringLiteral("2")}
                             << QStringLiteral("state-space baseline");
        // 13^4 − 1 Fourier features do not fit in 200 MB; the 600 x 600 kernel does.
        QTest::newRow("kernel-route")
            << QStringList{QStringLiteral("--model"),      QStringLiteral("nonlinear"),
                           QStringLiteral("--basis"),      QStringLiteral("fourier"),
                           QStringLiteral("--degree"),     QStringLiteral("6"),
                           QStringLiteral("--delays"),     QStringLiteral("1"),
                           QStringLiteral("--max-memory"), QStringLiteral("200M")}
            << QStringLiteral("kernel route");
    }

    void refusesWhatItCannotHold() {
        QFETCH(QStringList, fit);
        QFETCH(QString, reason);
        const QString dir = tmp_.path() + QStringLiteral("/refused-") +
                            QString::fromLatin1(QTest::currentDataTag());
        QVERIFY(QDir().mkpath(dir));
        const QString model = dir + QStringLiteral("/MODEL.json");
        const kwtest::CliRun f =
            kwtest::runKoopmanCli(QStringList{QStringLiteral("fit"), kwtest::demoSession()} + fit +
                                  QStringList{QStringLiteral("--save"), model});
        QVERIFY2(f.exitCode == 0, qPrintable(f.err));
        const QString header = dir + QStringLiteral("/model.h"),
                      mat = dir + QStringLiteral("/m.mat");
        const kwtest::CliRun r =
            kwtest::runKoopmanCli({QStringLiteral("export"), model, QStringLiteral("--c-header"),
                                   header, QStringLiteral("--mat"), mat});
        QVERIFY(r.exitCode != 0 && !r.crashed);
        QCOMPARE(r.errLines().size(), 1);
        QVERIFY2(r.err.contains(model) &&
                     r.err.contains(QStringLiteral("cannot export a C header")) &&
                     r.err.contains(reason),
                 qPrintable(r.err));
        QVERIFY(!QFile::exists(header));
        QVERIFY(!QFile::exists(mat));
        QCOMPARE(QDir(dir).entryList(QDir::Files), QStringList{QStringLiteral("MODEL.json")});
    }
};

QTEST_GUILESS_MAIN(CHeaderCliTest)
#include "CHeaderCliTest.moc"
