// The guard's rate: the environment's rate wins, a cached rate is used only for the machine
// and BLAS it was measured with, anything else is measured and cached afresh; the seconds
// and the words the GUI shows follow from it.
#include "TestSupport.h"

#include "koopman/evaluation/MachineRate.h"

#include <nlohmann/json.hpp>

#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>
#include <thread>

namespace {

void writeJson(const QString& path, const nlohmann::json& j) {
    std::ofstream(path.toStdString()) << j.dump();
}

nlohmann::json readJson(const QString& path) {
    std::ifstream in(path.toStdString());
    return nlohmann::json::parse(in);
}

} // namespace

class MachineRateTest : public QObject {
    Q_OBJECT

private slots:
    void init() { qunsetenv("KOOPMAN_FLOPS_RATE"); }
    void cleanup() { qunsetenv("KOOPMAN_FLOPS_RATE"); }

    void theEnvironmentRateWinsOverTheCache() {
        QTemporaryDir dir;
        const QString cache = dir.filePath(QStringLiteral("rate.json"));
        writeJson(cache, {{"key", koopman::machineRateKey()}, {"flops_per_second", 7e9}});
        qputenv("KOOPMAN_FLOPS_RATE", "3.5e9");
        const koopman::MachineRate r = koopman::machineRate(cache.toStdString());
        QCOMPARE(r.flopsPerSecond, 3.5e9);
        QCOMPARE(QString::fromStdString(r.source), QStringLiteral("KOOPMAN_FLOPS_RATE"));
    }

    void aBadEnvironmentRateIsIgnored() {
        QTemporaryDir dir;
        const QString cache = dir.filePath(QStringLiteral("rate.json"));
        writeJson(cache, {{"key", koopman::machineRateKey()}, {"flops_per_second", 7e9}});
        for (const char* bad : {"fast", "-1", "0", "2e9x"}) {
            qputenv("KOOPMAN_FLOPS_RATE", bad);
            const koopman::MachineRate r = koopman::machineRate(cache.toStdString());
            QCOMPARE(QString::fromStdString(r.source), QStringLiteral("cached"));
            QCOMPARE(r.flopsPerSecond, 7e9);
        }
    }

    void aCacheOfThisMachineIsUsedWithoutMeasuring() {
        QTemporaryDir dir;
        const QString cache = dir.filePath(QStringLiteral("rate.json"));
        writeJson(cache, {{"key", koopman::machineRateKey()}, {"flops_per_second", 1.25e10}});
        const koopman::MachineRate known = koopman::knownMachineRate(cache.toStdString());
        QCOMPARE(QString::fromStdString(known.source), QStringLiteral("cached"));
        QCOMPARE(known.flopsPerSecond, 1.25e10);
        QCOMPARE(koopman::machineRate(cache.toStdString()).flopsPerSecond, 1.25e10);
    }

    void anotherMachinesCacheIsMeasuredAgainAndReplaced() {
        QTemporaryDir dir;
        const QString cache = dir.filePath(QStringLiteral("sub/folder/rate.json"));
        QVERIFY(QDir().mkpath(dir.filePath(QStringLiteral("sub/folder"))));
        writeJson(cache, {{"key", "OpenBLAS 0.0.1 (an older machine)"}, {"flops_per_second", 1.0}});
        QCOMPARE(QString::fromStdString(koopman::knownMachineRate(cache.toStdString()).source),
                 QStringLiteral("nominal"));
        const koopman::MachineRate r = koopman::machineRate(cache.toStdString(), 0.2);
        QCOMPARE(QString::fromStdString(r.source), QStringLiteral("measured"));
        // Any machine that runs this suite does more than 50 MFLOP/s in DGEMM.
        QVERIFY2(r.flopsPerSecond > 5e7, qPrintable(QString::number(r.flopsPerSecond)));
        const nlohmann::json written = readJson(cache);
        QCOMPARE(QString::fromStdString(written["key"].get<std::string>()),
                 QString::fromStdString(koopman::machineRateKey()));
        QCOMPARE(written["flops_per_second"].get<double>(), r.flopsPerSecond);
        QCOMPARE(written["load_per_core"].get<double>(), 0.2);
        // The next process finds it, busy or not.
        for (const double load : {0.0, 0.2, 3.0})
            QCOMPARE(QString::fromStdString(koopman::machineRate(cache.toStdString(), load).source),
                     QStringLiteral("cached"));
    }

    // A rate measured while other work shared the cores is used while the machine stays busy,
    // and measured again once it is quiet.
    void aRateMeasuredBusyIsMeasuredAgainWhenTheMachineIsQuiet() {
        QTemporaryDir dir;
        const QString cache = dir.filePath(QStringLiteral("rate.json"));
        writeJson(cache, {{"key", koopman::machineRateKey()},
                          {"flops_per_second", 1.0},
                          {"load_per_core", 3.0}});
        const koopman::MachineRate busy = koopman::machineRate(cache.toStdString(), 2.5);
        QCOMPARE(QString::fromStdString(busy.source), QStringLiteral("cached"));
        QCOMPARE(busy.flopsPerSecond, 1.0);

        const koopman::MachineRate quiet = koopman::machineRate(cache.toStdString(), 0.1);
        QCOMPARE(QString::fromStdString(quiet.source), QStringLiteral("measured"));
        QVERIFY2(quiet.flopsPerSecond > 5e7, qPrintable(QString::number(quiet.flopsPerSecond)));
        const nlohmann::json written = readJson(cache);
        QCOMPARE(written["flops_per_second"].get<double>(), quiet.flopsPerSecond);
        QCOMPARE(written["load_per_core"].get<double>(), 0.1);
        // Measured quiet now: kept, however busy the machine becomes.
        QCOMPARE(QString::fromStdString(koopman::machineRate(cache.toStdString(), 4.0).source),
                 QStringLiteral("cached"));
    }

    void aMeasurementAgainKeepsTheLargerRate() {
        QTemporaryDir dir;
        const QString cache = dir.filePath(QStringLiteral("rate.json"));
        const double unbeatable = 1e18; // no machine measures this
        writeJson(cache, {{"key", koopman::machineRateKey()},
                          {"flops_per_second", unbeatable},
                          {"load_per_core", 1.5}});
        const koopman::MachineRate r = koopman::machineRate(cache.toStdString(), 0.0);
        QCOMPARE(QString::fromStdString(r.source), QStringLiteral("measured"));
        QCOMPARE(r.flopsPerSecond, unbeatable);
        QCOMPARE(readJson(cache)["load_per_core"].get<double>(), 0.0);
    }

    void aCacheWithoutItsLoadCountsAsMeasuredQuiet() {
        QTemporaryDir dir;
        const QString cache = dir.filePath(QStringLiteral("rate.json"));
        writeJson(cache, {{"key", koopman::machineRateKey()}, {"flops_per_second", 2.5e9}});
        for (const double load : {0.0, 3.0})
            QCOMPARE(koopman::machineRate(cache.toStdString(), load).flopsPerSecond, 2.5e9);
    }

    void theLoadPerCoreIsReadFromTheSystem() {
        const double load = koopman::loadPerCore();
        QVERIFY(std::isfinite(load) && load >= 0.0);
        if (QFileInfo::exists(QStringLiteral("/proc/loadavg"))) {
            std::ifstream in("/proc/loadavg");
            double oneMinute = -1.0;
            in >> oneMinute;
            const double cores = double(std::max(1u, std::thread::hardware_concurrency()));
            // The 1-minute average moves slowly: read twice within microseconds.
            QVERIFY2(std::abs(load - oneMinute / cores) < 0.05,
                     qPrintable(QStringLiteral("%1 vs %2").arg(load).arg(oneMinute / cores)));
        }
    }

    void aMissingOrCorruptCacheIsMeasuredAndWritten() {
        QTemporaryDir dir;
        const QString missing = dir.filePath(QStringLiteral("new/rate.json"));
        QCOMPARE(QString::fromStdString(koopman::machineRate(missing.toStdString()).source),
                 QStringLiteral("measured"));
        QVERIFY(QFileInfo::exists(missing)); // its folder was created
        const QString corrupt = dir.filePath(QStringLiteral("corrupt.json"));
        std::ofstream(corrupt.toStdString()) << "{\"key\": ";
        QCOMPARE(QString::fromStdString(koopman::machineRate(corrupt.toStdString()).source),
                 QStringLiteral("measured"));
        QVERIFY(readJson(corrupt).contains("flops_per_second"));
    }

    void theKeyNamesTheBlasAndTheCores() {
        const QString key = QString::fromStdString(koopman::machineRateKey());
        QVERIFY2(key.contains(QStringLiteral("OpenBLAS")), qPrintable(key));
        QVERIFY2(key.contains(QStringLiteral("cores ")), qPrintable(key));
    }

    void secondsAndWords() {
        QCOMPARE(koopman::estimatedSeconds(1e10, 5e9), 2.0);
        QCOMPARE(koopman::estimatedSeconds(4e9), 4e9 / koopman::kNominalFlopsPerSecond);
        QCOMPARE(koopman::estimatedSeconds(4e9, 0.0), 2.0); // no rate: the nominal one
        QCOMPARE(QString::fromStdString(koopman::durationInWords(0.4)),
                 QStringLiteral("under a second"));
        QCOMPARE(QString::fromStdString(koopman::durationInWords(42.2)),
                 QStringLiteral("about 42 s"));
        QCOMPARE(QString::fromStdString(koopman::durationInWords(180.0)),
                 QStringLiteral("about 3 min"));
        QCOMPARE(QString::fromStdString(koopman::durationInWords(2.5 * 3600.0)),
                 QStringLiteral("about 2.5 h"));
        QCOMPARE(QString::fromStdString(koopman::durationInWords(4 * 86400.0)),
                 QStringLiteral("about 4 days"));
    }
};

QTEST_GUILESS_MAIN(MachineRateTest)
#include "MachineRateTest.moc"
