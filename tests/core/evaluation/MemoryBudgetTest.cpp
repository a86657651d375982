// The memory guard: sizes parsed and printed, a fit that can never fit refused at once with
// the numbers, one that fits the total but not what is free waiting for a release.
#include "TestSupport.h"

#include "koopman/Error.h"
#include "koopman/evaluation/MemoryBudget.h"

#include <QtTest>

#include <atomic>
#include <thread>

using koopman::MemoryBudget;

class MemoryBudgetTest : public QObject {
    Q_OBJECT

private slots:
    void parsesSizesWithBinarySuffixes_data() {
        QTest::addColumn<QString>("text");
        QTest::addColumn<double>("bytes");
        QTest::newRow("plain") << "123" << 123.0;
        QTest::newRow("K") << "1K" << 1024.0;
        QTest::newRow("k lower") << "2k" << 2048.0;
        QTest::newRow("M fraction") << "1.5M" << 1.5 * 1024 * 1024;
        QTest::newRow("G") << "16G" << 16.0 * 1024 * 1024 * 1024;
        QTest::newRow("GiB") << "2GiB" << 2.0 * 1024 * 1024 * 1024;
        QTest::newRow("MB") << "3MB" << 3.0 * 1024 * 1024;
        QTest::newRow("B") << "10B" << 10.0;
    }
    void parsesSizesWithBinarySuffixes() {
        QFETCH(QString, text);
        QFETCH(double, bytes);
        QCOMPARE(koopman::parseByteSize(text.toStdString()), bytes);
    }

    void rejectsBadSizesNamingTheOption_data() {
        QTest::addColumn<QString>("text");
        QTest::newRow("word") << "lots";
        QTest::newRow("negative") << "-5G";
        QTest::newRow("zero") << "0";
        QTest::newRow("bad suffix") << "12X";
        QTest::newRow("empty") << "";
    }
    void rejectsBadSizesNamingTheOption() {
        QFETCH(QString, text);
        try {
            (void)koopman::parseByteSize(text.toStdString(), "--max-memory");
            QFAIL("accepted a bad size");
        } catch (const koopman::InputError& e) {
            QVERIFY(QString::fromUtf8(e.what()).startsWith(QStringLiteral("--max-memory")));
        }
    }

    void formatsBytesInBinaryUnits() {
        QCOMPARE(koopman::formatBytes(930), std::string("930 bytes"));
        QCOMPARE(koopman::formatBytes(1536), std::string("1.50 KiB"));
        QCOMPARE(koopman::formatBytes(49.2 * 1024 * 1024 * 1024), std::string("49.2 GiB"));
        QCOMPARE(koopman::formatBytes(512.0 * 1024 * 1024), std::string("512 MiB"));
    }

    void timeEstimateUsesTheNominalRate() {
        KW_EXPECT_NEAR(koopman::estimatedSeconds(4e9), 4e9 / koopman::kNominalFlopsPerSecond,
                       1e-15);
    }

    void readsTheSystemsAvailableMemory() {
        QVERIFY(koopman::availableSystemMemory() > 0.0);
        KW_EXPECT_NEAR(MemoryBudget::systemDefaultBytes(),
                       koopman::kDefaultMemoryFraction * koopman::availableSystemMemory(),
                       0.05); // MemAvailable moves a little between the two reads
    }

    void refusesAtOnceWhatCanNeverFit() {
        MemoryBudget budget(1000.0, "--max-memory");
        QVERIFY(!budget.canEverFit(1001.0));
        QVERIFY(budget.canEverFit(1000.0));
        QVERIFY_THROWS_EXCEPTION(koopman::RefusedError, (void)budget.reserve(1001.0));
        QCOMPARE(budget.reserved(), 0.0);

        koopman::ResourceEstimate estimate;
        estimate.bytes = 4096.0;
        estimate.breakdown = "Gram 22² doubles";
        const QString message =
            QString::fromStdString(budget.refusalMessage(estimate, "lifted_dim 21"));
        QVERIFY2(message.contains(QStringLiteral("4.00 KiB")), qPrintable(message));
        QVERIFY2(message.contains(QStringLiteral("1000 bytes")), qPrintable(message));
        QVERIFY2(message.contains(QStringLiteral("Gram 22")), qPrintable(message));
        QVERIFY2(message.contains(QStringLiteral("lifted_dim 21")), qPrintable(message));
        QVERIFY2(message.contains(QStringLiteral("--max-memory")), qPrintable(message));
        QVERIFY2(message.contains(QStringLiteral("sparse-fourier")), qPrintable(message));
    }

    void reservationsAddUpAndRelease() {
        MemoryBudget budget(100.0, "test");
        {
            auto a = budget.reserve(30.0);
            auto b = budget.reserve(70.0);
            QCOMPARE(budget.reserved(), 100.0);
            auto moved = std::move(a);
            QCOMPARE(budget.reserved(), 100.0);
            moved.release();
            QCOMPARE(budget.reserved(), 70.0);
        }
        QCOMPARE(budget.reserved(), 0.0);
    }

    void waitsUntilAnotherFitReleases() {
        MemoryBudget budget(100.0, "test");
        auto first = budget.reserve(60.0);
        std::atomic<bool> got{false};
        std::thread second([&] {
            auto r = budget.reserve(60.0); // fits the total, not what is free now
            got = true;
        });
        // It must still be waiting while the first holds its bytes.
        QTest::qWait(150);
        QVERIFY(!got.load());
        first.release();
        QTRY_VERIFY_WITH_TIMEOUT(got.load(), 5000);
        second.join();
        QCOMPARE(budget.reserved(), 0.0);
    }

    void cancelStopsTheWait() {
        MemoryBudget budget(100.0, "test");
        auto first = budget.reserve(80.0);
        std::atomic<bool> cancel{false};
        std::atomic<bool> stopped{false};
        std::thread waiter([&] {
            try {
                auto r = budget.reserve(50.0, &cancel);
            } catch (const koopman::CancelledError&) {
                stopped = true; // a cancel, not a refusal
            }
        });
        cancel = true;
        QTRY_VERIFY_WITH_TIMEOUT(stopped.load(), 5000);
        waiter.join();
        QCOMPARE(budget.reserved(), 80.0);
    }

    void rejectsANonPositiveTotal() {
        QVERIFY_THROWS_EXCEPTION(koopman::InputError, MemoryBudget(0.0, "--max-memory"));
    }
};

QTEST_GUILESS_MAIN(MemoryBudgetTest)
#include "MemoryBudgetTest.moc"
