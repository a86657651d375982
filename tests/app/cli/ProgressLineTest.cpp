// The CLI's progress line: its words, that it is rewritten in place and ended with a newline,
// and that a disabled line (quiet, or stderr not a terminal) writes nothing at all.
#include "cli/ProgressLine.h"

#include <QTemporaryFile>
#include <QtTest>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace {

/// What `body` writes to stderr.
template <typename Body> std::string capturedStderr(const Body& body) {
    QTemporaryFile file;
    if (!file.open())
        return "cannot open a temporary file";
    std::fflush(stderr);
    const int saved = ::dup(STDERR_FILENO);
    ::dup2(file.handle(), STDERR_FILENO);
    body();
    std::fflush(stderr);
    ::dup2(saved, STDERR_FILENO);
    ::close(saved);
    std::ifstream in(file.fileName().toStdString());
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

} // namespace

class ProgressLineTest : public QObject {
    Q_OBJECT

private slots:
    void formatSaysWhatHowFarAndHowLong() {
        QCOMPARE(QString::fromStdString(
                     kwcli::ProgressLine::format("[3/12] fourier/linear", 0.25, 30.0, 30.0)),
                 QStringLiteral("[3/12] fourier/linear 25% · 0:30 elapsed · about 1:30 left"));
        QCOMPARE(QString::fromStdString(kwcli::ProgressLine::format("fit", 0.5, 3725.0, 3725.0)),
                 QStringLiteral("fit 50% · 1:02:05 elapsed · about 1:02:05 left"));
        // The time left comes from the current stage alone.
        QCOMPARE(QString::fromStdString(kwcli::ProgressLine::format("scoring", 0.5, 100.0, 4.0)),
                 QStringLiteral("scoring 50% · 1:40 elapsed · about 0:04 left"));
        // No guess of the remaining time before 1 % is done, none when all is.
        QCOMPARE(QString::fromStdString(kwcli::ProgressLine::format("fit", 0.001, 5.0, 5.0)),
                 QStringLiteral("fit 0% · 0:05 elapsed"));
        QCOMPARE(QString::fromStdString(kwcli::ProgressLine::format("scoring", 1.0, 5.0, 5.0)),
                 QStringLiteral("scoring 100% · 0:05 elapsed"));
        QCOMPARE(QString::fromStdString(kwcli::ProgressLine::format("fit", std::nan(""), 1.0, 1.0)),
                 QStringLiteral("fit 0% · 0:01 elapsed"));
    }

    void anEnabledLineIsRewrittenInPlaceAndEnded() {
        const std::string text = capturedStderr([] {
            kwcli::ProgressLine line(true, std::chrono::milliseconds(0));
            line.update("fit", 0.5);
        });
        QVERIFY2(text.rfind("\rfit 50% · ", 0) == 0, text.c_str());
        QVERIFY(text.find("\033[K") != std::string::npos);
        QCOMPARE(text.back(), '\n');
    }

    void aDisabledLineWritesNothing() {
        const std::string text = capturedStderr([] {
            kwcli::ProgressLine line(false, std::chrono::milliseconds(0));
            line.update("fit", 0.5);
            line.finish();
        });
        QCOMPARE(QString::fromStdString(text), QString());
    }

    void nothingBeforeTheFirstSecond() {
        const std::string text = capturedStderr([] {
            kwcli::ProgressLine line(true); // the default: shown after a second
            line.update("fit", 0.5);
        });
        QCOMPARE(QString::fromStdString(text), QString());
    }
};

QTEST_GUILESS_MAIN(ProgressLineTest)
#include "ProgressLineTest.moc"
