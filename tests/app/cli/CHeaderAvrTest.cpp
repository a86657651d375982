// The generated C header on the rig's microcontroller (docs/export.md, "C header"): a model
// fitted and exported by the built CLI is compiled with a tiny main by avr-gcc for the
// atmega2560 in float (-std=c99 -pedantic -Wall -Wextra -Werror -Os), and avr-size's flash and
// static RAM are printed and held to the chip's 256 KiB and 8 KiB. The same model compiled with
// KW_ROM=__flash (-std=gnu99: avr-gcc's named address space) keeps its constants in flash, so
// its RAM must shrink by at least the bytes of the matrices. The rig firmware's optional
// on-board prediction (packaging/firmware/build.sh with KW_RIG_MODEL) builds with such a header.
// Skips where avr-gcc is absent (packaging/install-deps.sh --firmware installs it).
#include "CHeaderSupport.h"

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtTest>

Q_DECLARE_METATYPE(QStringList)

namespace {

// Inputs and outputs through volatile globals, so that the compiler keeps every step.
constexpr const char* kMain = R"(#include "model.h"

#define RECENT ((MODEL_DELAYS + 1) * MODEL_OUTPUTS + MODEL_DELAYS * MODEL_INPUTS)

volatile KW_REAL kw_recent[RECENT];
volatile KW_REAL kw_input[MODEL_INPUTS];
volatile KW_REAL kw_output[MODEL_OUTPUTS];
static model_state state;

int main(void) {
    KW_REAL y[(MODEL_DELAYS + 1) * MODEL_OUTPUTS];
    KW_REAL u[MODEL_DELAYS * MODEL_INPUTS + 1];
    KW_REAL in[MODEL_INPUTS], out[MODEL_OUTPUTS];
    int i;
    for (i = 0; i < (MODEL_DELAYS + 1) * MODEL_OUTPUTS; ++i)
        y[i] = kw_recent[i];
    for (i = 0; i < MODEL_DELAYS * MODEL_INPUTS; ++i)
        u[i] = kw_recent[(MODEL_DELAYS + 1) * MODEL_OUTPUTS + i];
    model_init(&state, y, u);
    for (;;) {
        for (i = 0; i < MODEL_INPUTS; ++i)
            in[i] = kw_input[i];
        if (model_step(&state, in, out) != 0)
            model_init(&state, y, u);
        for (i = 0; i < MODEL_OUTPUTS; ++i)
            kw_output[i] = out[i];
    }
}
)";

struct Size {
    long flash = -1;
    long ram = -1;
};

} // namespace

class CHeaderAvrTest : public QObject {
    Q_OBJECT

    QTemporaryDir tmp_;
    QString gcc_;
    QString size_;

    /// Compiles `dir`/main.c for the atmega2560; avr-size's "Program" and "Data" bytes.
    Size build(const QString& dir, const QStringList& extra, const QString& name, QString* log) {
        const QString elf = dir + QLatin1Char('/') + name + QStringLiteral(".elf");
        QStringList args{QStringLiteral("-mmcu=atmega2560"),
                         QStringLiteral("-Os"),
                         QStringLiteral("-Wall"),
                         QStringLiteral("-Wextra"),
                         QStringLiteral("-Werror"),
                         QStringLiteral("-DKW_REAL=float"),
                         QStringLiteral("-I") + dir};
        args << extra << dir + QStringLiteral("/main.c") << QStringLiteral("-o") << elf
             << QStringLiteral("-lm");
        QString out;
        if (kwtest::runTool(gcc_, args, &out, log) != 0)
            return {};
        QString report;
        if (kwtest::runTool(size_, {QStringLiteral("-C"), QStringLiteral("--mcu=atmega2560"), elf},
                            &report, log) != 0)
            return {};
        const auto flash =
            QRegularExpression(QStringLiteral("Program:\\s+(\\d+) bytes")).match(report);
        const auto ram = QRegularExpression(QStringLiteral("Data:\\s+(\\d+) bytes")).match(report);
        *log = report;
        if (!flash.hasMatch() || !ram.hasMatch())
            return {};
        return {flash.captured(1).toLong(), ram.captured(1).toLong()};
    }

private slots:
    void initTestCase() {
        QVERIFY(tmp_.isValid());
        gcc_ = QStandardPaths::findExecutable(QStringLiteral("avr-gcc"));
        size_ = QStandardPaths::findExecutable(QStringLiteral("avr-size"));
        if (gcc_.isEmpty() || size_.isEmpty())
            QSKIP("avr-gcc or avr-size not installed (packaging/install-deps.sh --firmware)");
    }

    void fitsTheAtmega2560_data() {
        QTest::addColumn<QStringList>("fit");
        // The KW_REAL numbers of the matrices and the Gaussian centres (the scaling vectors and
        // σ² are left out: a one-entry array or a scalar may be folded into the code).
        QTest::addColumn<int>("constants");
        const auto row = [](const char* name, const char* args, int constants) {
            QTest::newRow(name) << QString::fromLatin1(args).split(QLatin1Char(' ')) << constants;
        };
        // p = q = 3, N = 3 + 6 + 1 = 10: A 10 x 10, B 10 x 1.
        row("klm-monomial-d1", "--model linear --basis monomial --degree 2 --delays 1", 110);
        // p = 4, 10 centres: W 1 x 15, centres 10 x 4.
        row("knm-gaussian-d1", "--model nonlinear --basis gaussian --degree 10 --delays 1", 55);
        // p = q = 5, N = 5 + 15 + 1 = 21; relifted: the output row of A and H_1 (21 each), B 1.
        row("kbm-hermite-d2-relifted",
            "--model bilinear --basis hermite --degree 2 --delays 2 --rollout relifted", 43);
    }

    void fitsTheAtmega2560() {
        QFETCH(QStringList, fit);
        QFETCH(int, constants);
        const QString dir =
            tmp_.path() + QLatin1Char('/') + QString::fromLatin1(QTest::currentDataTag());
        QVERIFY(QDir().mkpath(dir));
        const QString failed = kwtest::fitAndExport(fit, kwtest::demoSession(), dir);
        QVERIFY2(failed.isEmpty(), qPrintable(failed));
        QVERIFY(kwtest::writeText(dir + QStringLiteral("/main.c"), kMain));

        QString log;
        const Size plain = build(dir, {QStringLiteral("-std=c99"), QStringLiteral("-pedantic")},
                                 QStringLiteral("plain"), &log);
        QVERIFY2(plain.flash > 0, qPrintable(log));
        const Size rom =
            build(dir, {QStringLiteral("-std=gnu99"), QStringLiteral("-DKW_ROM=__flash")},
                  QStringLiteral("rom"), &log);
        QVERIFY2(rom.flash > 0, qPrintable(log));
        qInfo("%s on the atmega2560 (float, -Os): flash %ld bytes, static RAM %ld bytes; "
              "with KW_ROM=__flash: flash %ld, static RAM %ld",
              QTest::currentDataTag(), plain.flash, plain.ram, rom.flash, rom.ram);
        QVERIFY(plain.flash <= 256L * 1024 && plain.ram <= 8L * 1024);
        QVERIFY(rom.flash <= 256L * 1024 && rom.ram <= 8L * 1024);
        // The matrices leave RAM: at least 4 bytes a float less (the counts above).
        QVERIFY2(plain.ram - rom.ram >= 4L * constants,
                 qPrintable(QStringLiteral("RAM %1 -> %2").arg(plain.ram).arg(rom.ram)));
    }

    /// The firmware with -DKW_RIG_MODEL: a KLM of the one-chamber demo session, exported as
    /// rig_model.h, compiled into the soft2d sketch by build.sh (avr-g++, -Wextra -Werror).
    void firmwareBuildsWithModel() {
        const QString dir = tmp_.path() + QStringLiteral("/firmware-model");
        QVERIFY(QDir().mkpath(dir));
        const QString model = dir + QStringLiteral("/MODEL.json");
        const kwtest::CliRun fit = kwtest::runKoopmanCli(
            {QStringLiteral("fit"), kwtest::demoSession(), QStringLiteral("--model"),
             QStringLiteral("linear"), QStringLiteral("--basis"), QStringLiteral("monomial"),
             QStringLiteral("--degree"), QStringLiteral("2"), QStringLiteral("--save"), model});
        QVERIFY2(fit.exitCode == 0, qPrintable(fit.err));
        const QString header = dir + QStringLiteral("/rig_model.h");
        const kwtest::CliRun ex = kwtest::runKoopmanCli(
            {QStringLiteral("export"), model, QStringLiteral("--c-header"), header});
        QVERIFY2(ex.exitCode == 0, qPrintable(ex.err));

        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("KW_RIG_MODEL"), header);
        p.setProcessEnvironment(env);
        p.start(QStringLiteral("sh"),
                {QStringLiteral(KW_SOURCE_DIR) + QStringLiteral("/packaging/firmware/build.sh"),
                 dir + QStringLiteral("/out")});
        QVERIFY(p.waitForStarted(30000));
        QVERIFY(p.waitForFinished(500000));
        const QString out = QString::fromUtf8(p.readAllStandardOutput());
        const QString err = QString::fromUtf8(p.readAllStandardError());
        if (out.contains(QStringLiteral("skipped")))
            QSKIP(qPrintable(out.trimmed()));
        QVERIFY2(p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0, qPrintable(err));
        QVERIFY(QFile::exists(dir + QStringLiteral("/out/koopman_rig-soft2d-model.hex")));
        const int at = out.indexOf(QStringLiteral("koopman_rig-soft2d-model.hex"));
        QVERIFY(at >= 0);
        qInfo("firmware with on-board prediction: %s", qPrintable(out.mid(at).simplified()));
    }
};

QTEST_GUILESS_MAIN(CHeaderAvrTest)
#include "CHeaderAvrTest.moc"
