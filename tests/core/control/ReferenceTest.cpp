// REF.csv (CONTRACT.md: header `t,<output names…>`, one row per sample at Ts): read back to
// the numbers written, the preview holding the last value past the end, and every bad file
// refused with a message naming the file and the row and column at fault.
#include "TestSupport.h"

#include "koopman/Error.h"
#include "koopman/control/Reference.h"

#include <QTemporaryDir>
#include <QtTest>

#include <fstream>

namespace {

const koopman::ChannelList kOutputs{{"tip_x", "mm"}, {"tip_y", "mm"}};

std::string write(const QTemporaryDir& dir, const char* name, const std::string& text) {
    const std::string path = dir.filePath(QString::fromLatin1(name)).toStdString();
    std::ofstream(path) << text;
    return path;
}

} // namespace

class ReferenceTest : public QObject {
    Q_OBJECT

private slots:
    void readsAndPreviews() {
        QTemporaryDir dir;
        const std::string file =
            write(dir, "ref.csv", "t,tip_x,tip_y\n0,1,-1\n0.1,2,-2\n0.2,3.5,-3\n");
        const koopman::Reference ref = koopman::readReferenceCsv(file, kOutputs, 0.1);
        QCOMPARE(ref.samples(), koopman::Index(3));
        QCOMPARE(ref.values(2, 0), 3.5);
        QCOMPARE(ref.values(1, 1), -2.0);
        const koopman::Matrix p = ref.preview(0, 4); // r_1 … r_4: r_3, r_4 hold r_2
        QCOMPARE(p.rows(), koopman::Index(4));
        QCOMPARE(p(0, 0), 2.0);
        QCOMPARE(p(1, 0), 3.5);
        QCOMPARE(p(2, 0), 3.5);
        QCOMPARE(p(3, 1), -3.0);
    }

    void badFilesAreNamed_data() {
        QTest::addColumn<QString>("text");
        QTest::addColumn<QStringList>("mentions");
        QTest::newRow("outputs out of order") << "t,tip_y,tip_x\n0,1,2\n"
                                              << QStringList{"row 1", "t,tip_x,tip_y"};
        QTest::newRow("no t column") << "time,tip_x,tip_y\n0,1,2\n" << QStringList{"row 1"};
        QTest::newRow("t off the grid") << "t,tip_x,tip_y\n0,1,2\n0.15,1,2\n"
                                        << QStringList{"row 3", "column 't'"};
        QTest::newRow("not a number") << "t,tip_x,tip_y\n0,1,2\n0.1,abc,2\n"
                                      << QStringList{"row 3", "tip_x"};
        QTest::newRow("NaN") << "t,tip_x,tip_y\n0,nan,2\n" << QStringList{"row 2", "tip_x"};
        QTest::newRow("ragged") << "t,tip_x,tip_y\n0,1\n" << QStringList{"row 2"};
        QTest::newRow("header only") << "t,tip_x,tip_y\n" << QStringList{};
    }
    void badFilesAreNamed() {
        QFETCH(QString, text);
        QFETCH(QStringList, mentions);
        QTemporaryDir dir;
        const std::string file = write(dir, "bad-ref.csv", text.toStdString());
        try {
            (void)koopman::readReferenceCsv(file, kOutputs, 0.1);
            QFAIL("accepted");
        } catch (const koopman::InputError& e) {
            const QString message = QString::fromUtf8(e.what());
            QVERIFY2(message.contains(QStringLiteral("bad-ref.csv")), e.what());
            for (const QString& m : mentions)
                QVERIFY2(message.contains(m), e.what());
        }
    }

    void missingFileIsNamed() {
        QVERIFY_THROWS_EXCEPTION(koopman::InputError, (void)koopman::readReferenceCsv(
                                                          "/nonexistent/ref.csv", kOutputs, 0.1));
    }
};

QTEST_GUILESS_MAIN(ReferenceTest)
#include "ReferenceTest.moc"
