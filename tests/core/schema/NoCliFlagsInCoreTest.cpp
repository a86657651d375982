// The engine speaks in parameters, not in command-line flags: no text of core/ (messages,
// comments) names a `--option`; the CLI maps parameters to its flags (docs/parameters.md).
#include "TestSupport.h"

#include <QtTest>

#include <fstream>
#include <regex>
#include <string>

class NoCliFlagsInCoreTest : public QObject {
    Q_OBJECT

private slots:
    void coreNamesNoFlag() {
        const std::filesystem::path core = kwtest::dataDir().parent_path().parent_path() / "core";
        if (!std::filesystem::exists(core / "include" / "koopman"))
            QSKIP("the source tree is not next to the tests");
        const std::regex flag("--[a-z]");
        QStringList found;
        int files = 0;
        for (const auto& entry : std::filesystem::recursive_directory_iterator(core)) {
            const std::string ext = entry.path().extension().string();
            if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp"))
                continue;
            ++files;
            std::ifstream in(entry.path());
            std::string line;
            for (int number = 1; std::getline(in, line); ++number)
                if (std::regex_search(line, flag))
                    found << QStringLiteral("%1:%2: %3")
                                 .arg(QString::fromStdString(entry.path().string()))
                                 .arg(number)
                                 .arg(QString::fromStdString(line).trimmed());
        }
        QVERIFY(files > 50);
        QVERIFY2(found.isEmpty(), qPrintable(found.join(QLatin1Char('\n'))));
    }
};

QTEST_GUILESS_MAIN(NoCliFlagsInCoreTest)
#include "NoCliFlagsInCoreTest.moc"
