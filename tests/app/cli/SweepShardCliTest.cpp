// Sweeps on a cluster (docs/cluster.md) end to end on the built CLI: a sweep run as 3 shards
// (sweep --shard I/3 --out PART.json) and merged (merge --report) gives the unsharded sweep's
// results.json, results.csv, tables.md, tables.tex and figures byte for byte, apart from the
// timings and the provenance's command line and date (normalised as docs/cluster.md says);
// the merge refuses a missing shard, a duplicate shard, another grid, another session, another
// sharding and a broken part with one line naming the file; and the Slurm script's dry run
// (packaging/slurm/sweep-array.sh) runs the shards and the merge locally to the same results.
#include "CliRunner.h"
#include "TestSupport.h"

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtTest>

#include <nlohmann/json.hpp>

namespace {

QString sessionDir() {
    return QString::fromStdString(
        (kwtest::dataDir() / "conformance" / "pendulum-session").string());
}

QString demoSession() {
    return QStringLiteral(KW_SOURCE_DIR "/resources/demo-session");
}

/// The sweep every case shards: 2 bases x 2 models x 2 degrees x 2 λ + the SSM = 17 cells,
/// one job so that every cell sees the same share of the machine's rate either way.
QStringList grid() {
    return {QStringLiteral("--bases"),    QStringLiteral("monomial,hermite"),
            QStringLiteral("--models"),   QStringLiteral("linear,bilinear"),
            QStringLiteral("--degrees"),  QStringLiteral("1-2"),
            QStringLiteral("--ridges"),   QStringLiteral("0,1e-6"),
            QStringLiteral("--baseline"), QStringLiteral("ssm"),
            QStringLiteral("--jobs"),     QStringLiteral("1"),
            QStringLiteral("--quiet")};
}

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

/// The documented normalisation (docs/cluster.md): the value of every line that holds a
/// timing or the provenance's command line or date becomes "…".
QByteArray normalised(const QString& path) {
    QByteArray text = readAll(path);
    static const QRegularExpression json(
        QStringLiteral("^(\\s*\"(?:fit_seconds|date|command_line)\": |  \"seconds\": ).*?(,?)$"),
        QRegularExpression::MultilineOption);
    static const QRegularExpression md(QStringLiteral("^(- Command: |- Date \\(UTC\\): ).*$"),
                                       QRegularExpression::MultilineOption);
    static const QRegularExpression tex(
        QStringLiteral("^(% Date \\(UTC\\): |  \\\\item Command: |  \\\\item Date \\(UTC\\): ).*$"),
        QRegularExpression::MultilineOption);
    QString s = QString::fromUtf8(text);
    if (path.endsWith(QLatin1String(".json")))
        s.replace(json, QStringLiteral("\\1…\\2"));
    else if (path.endsWith(QLatin1String(".md")))
        s.replace(md, QStringLiteral("\\1…"));
    else if (path.endsWith(QLatin1String(".tex")))
        s.replace(tex, QStringLiteral("\\1…"));
    else if (path.endsWith(QLatin1String(".csv"))) {
        // The fit_seconds column.
        QStringList lines = s.split(QLatin1Char('\n'));
        const int column =
            lines.front().split(QLatin1Char(',')).indexOf(QStringLiteral("\"fit_seconds\""));
        const int plain =
            lines.front().split(QLatin1Char(',')).indexOf(QStringLiteral("fit_seconds"));
        const int at = column >= 0 ? column : plain;
        for (QString& line : lines) {
            QStringList fields = line.split(QLatin1Char(','));
            if (at >= 0 && at < fields.size() && &line != &lines.front())
                fields[at] = QStringLiteral("…");
            line = fields.join(QLatin1Char(','));
        }
        s = lines.join(QLatin1Char('\n'));
    }
    return s.toUtf8();
}

} // namespace

class SweepShardCliTest : public QObject {
    Q_OBJECT

    QTemporaryDir dir_;
    QString path(const QString& name) const { return dir_.filePath(name); }

    static kwtest::CliRun cli(const QStringList& arguments) {
        return kwtest::runKoopmanCli(arguments, 600000);
    }

    QString runShard(const QString& session, const QStringList& gridArgs, int index, int count,
                     const QString& name) {
        const QString out = path(name);
        QStringList args{QStringLiteral("sweep"), session};
        args << gridArgs << QStringLiteral("--shard")
             << QStringLiteral("%1/%2").arg(index).arg(count) << QStringLiteral("--out") << out;
        const kwtest::CliRun r = cli(args);
        if (r.exitCode != 0)
            qWarning().noquote() << "shard failed:" << r.err;
        return r.exitCode == 0 ? out : QString();
    }

    static void oneLineNaming(const kwtest::CliRun& r, const QString& file) {
        QVERIFY(!r.crashed && !r.timedOut);
        QVERIFY(r.exitCode != 0);
        QCOMPARE(r.errLines().size(), 1);
        QVERIFY2(r.err.contains(QFileInfo(file).fileName()), qPrintable(r.err));
    }

    /// Every file of the unsharded report, compared with the merged one.
    void sameReport(const QString& merged) {
        const QDir full(path(QStringLiteral("full")));
        const QStringList files = full.entryList(QDir::Files, QDir::Name);
        QCOMPARE(QDir(merged).entryList(QDir::Files, QDir::Name), files);
        for (const char* name : {"results.json", "results.csv", "tables.md", "tables.tex"}) {
            const QString a = full.filePath(QString::fromLatin1(name));
            const QString b = QDir(merged).filePath(QString::fromLatin1(name));
            QVERIFY2(!readAll(a).isEmpty(), name);
            QVERIFY2(normalised(a) == normalised(b),
                     qPrintable(QStringLiteral("%1 differs between sweep --report and merge "
                                               "--report")
                                    .arg(QString::fromLatin1(name))));
        }
        // Figures: the same data drawn the same way (PNG bytes; a PDF carries its date).
        for (const QString& f : files)
            if (f.endsWith(QLatin1String(".png")))
                QVERIFY2(readAll(full.filePath(f)) == readAll(QDir(merged).filePath(f)),
                         qPrintable(f + QStringLiteral(" differs")));
    }

private slots:
    void initTestCase() {
        QVERIFY(dir_.isValid());
        QStringList args{QStringLiteral("sweep"), sessionDir()};
        args << grid() << QStringLiteral("--report") << path(QStringLiteral("full"));
        const kwtest::CliRun r = cli(args);
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        for (int i = 1; i <= 3; ++i)
            QVERIFY(!runShard(sessionDir(), grid(), i, 3, QStringLiteral("part-%1.json").arg(i))
                         .isEmpty());
    }

    void mergedThreeShardsEqualTheSweep() {
        // Any order of the parts.
        const kwtest::CliRun r =
            cli({QStringLiteral("merge"), path(QStringLiteral("part-3.json")),
                 path(QStringLiteral("part-1.json")), path(QStringLiteral("part-2.json")),
                 QStringLiteral("--report"), path(QStringLiteral("merged"))});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        sameReport(path(QStringLiteral("merged")));
    }

    void shardsAreDealtRoundRobin() {
        int total = 0;
        for (int i = 1; i <= 3; ++i) {
            const auto part = nlohmann::json::parse(
                readAll(path(QStringLiteral("part-%1.json").arg(i))).toStdString());
            QCOMPARE(part["cells_total"].get<int>(), 17);
            int k = i - 1;
            for (const auto& cell : part["cells"]) {
                QCOMPARE(cell["position"].get<int>(), k);
                k += 3;
            }
            total += int(part["cells"].size());
        }
        QCOMPARE(total, 17);
    }

    void missingShardIsRefused() {
        oneLineNaming(cli({QStringLiteral("merge"), path(QStringLiteral("part-1.json")),
                           path(QStringLiteral("part-2.json"))}),
                      path(QStringLiteral("part-1.json")));
    }

    void duplicateShardIsRefused() {
        const kwtest::CliRun r =
            cli({QStringLiteral("merge"), path(QStringLiteral("part-1.json")),
                 path(QStringLiteral("part-2.json")), path(QStringLiteral("part-2.json")),
                 path(QStringLiteral("part-3.json"))});
        oneLineNaming(r, path(QStringLiteral("part-2.json")));
        QVERIFY(r.err.contains(QLatin1String("twice")));
    }

    void anotherGridIsRefused() {
        QStringList other = grid();
        other[other.indexOf(QStringLiteral("1-2"))] = QStringLiteral("1-3");
        const QString odd = runShard(sessionDir(), other, 3, 3, QStringLiteral("odd-grid.json"));
        QVERIFY(!odd.isEmpty());
        const kwtest::CliRun r = cli({QStringLiteral("merge"), path(QStringLiteral("part-1.json")),
                                      path(QStringLiteral("part-2.json")), odd});
        oneLineNaming(r, odd);
        QVERIFY2(r.err.contains(QLatin1String("grid")), qPrintable(r.err));
    }

    void anotherSessionIsRefused() {
        QStringList demoGrid{
            QStringLiteral("--bases"), QStringLiteral("monomial"),  QStringLiteral("--models"),
            QStringLiteral("linear"),  QStringLiteral("--degrees"), QStringLiteral("1"),
            QStringLiteral("--jobs"),  QStringLiteral("1"),         QStringLiteral("--quiet")};
        const QString odd =
            runShard(demoSession(), demoGrid, 2, 3, QStringLiteral("odd-session.json"));
        QVERIFY(!odd.isEmpty());
        const kwtest::CliRun r = cli({QStringLiteral("merge"), path(QStringLiteral("part-1.json")),
                                      odd, path(QStringLiteral("part-3.json"))});
        oneLineNaming(r, odd);
        QVERIFY2(r.err.contains(QLatin1String("session")), qPrintable(r.err));
    }

    void anotherShardingIsRefused() {
        const QString half = runShard(sessionDir(), grid(), 1, 2, QStringLiteral("half.json"));
        QVERIFY(!half.isEmpty());
        oneLineNaming(cli({QStringLiteral("merge"), path(QStringLiteral("part-1.json")), half,
                           path(QStringLiteral("part-3.json"))}),
                      half);
    }

    void brokenPartIsRefused() {
        QFile f(path(QStringLiteral("broken.json")));
        QVERIFY(f.open(QIODevice::WriteOnly));
        const QByteArray good = readAll(path(QStringLiteral("part-2.json")));
        f.write(good.left(good.size() / 2));
        f.close();
        oneLineNaming(
            cli({QStringLiteral("merge"), path(QStringLiteral("part-1.json")),
                 path(QStringLiteral("broken.json")), path(QStringLiteral("part-3.json"))}),
            path(QStringLiteral("broken.json")));
        // A cell edited by hand no longer matches the grid's cell at its position.
        auto part = nlohmann::json::parse(good.toStdString());
        part["cells"][0]["label"] = "monomial/linear degree=9 d=1";
        QFile g(path(QStringLiteral("edited.json")));
        QVERIFY(g.open(QIODevice::WriteOnly));
        g.write(QByteArray::fromStdString(part.dump()));
        g.close();
        oneLineNaming(
            cli({QStringLiteral("merge"), path(QStringLiteral("part-1.json")),
                 path(QStringLiteral("edited.json")), path(QStringLiteral("part-3.json"))}),
            path(QStringLiteral("edited.json")));
    }

    void shardOptionsAreChecked() {
        QStringList args{QStringLiteral("sweep"), sessionDir()};
        args << grid();
        for (const QStringList& extra :
             {QStringList{QStringLiteral("--shard"), QStringLiteral("1/3")},
              QStringList{QStringLiteral("--out"), path(QStringLiteral("x.json"))},
              QStringList{QStringLiteral("--shard"), QStringLiteral("4/3"), QStringLiteral("--out"),
                          path(QStringLiteral("x.json"))},
              QStringList{QStringLiteral("--shard"), QStringLiteral("1/3"), QStringLiteral("--out"),
                          path(QStringLiteral("x.json")), QStringLiteral("--report"),
                          path(QStringLiteral("r"))}}) {
            const kwtest::CliRun r = cli(args + extra);
            QVERIFY(r.exitCode != 0);
            QCOMPARE(r.errLines().size(), 1);
            QVERIFY(!QFile::exists(path(QStringLiteral("x.json"))));
        }
    }

    void slurmDryRunMergesLocally() {
        const QString script = QStringLiteral(KW_SOURCE_DIR "/packaging/slurm/sweep-array.sh");
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("KW_CLI"), QStringLiteral(KW_BIN_DIR "/koopman-cli"));
        env.insert(QStringLiteral("KOOPMAN_PLUGIN_PATH"), QStringLiteral(KW_PLUGIN_DIR));
        p.setProcessEnvironment(env);
        QStringList args{script,
                         QStringLiteral("--dry-run"),
                         QStringLiteral("--shards"),
                         QStringLiteral("3"),
                         QStringLiteral("--parts"),
                         path(QStringLiteral("slurm-parts")),
                         QStringLiteral("--report"),
                         path(QStringLiteral("slurm-report")),
                         QStringLiteral("--"),
                         sessionDir()};
        args << grid();
        p.start(QStringLiteral("bash"), args);
        QVERIFY(p.waitForFinished(600000));
        const QString out = QString::fromUtf8(p.readAllStandardOutput());
        QVERIFY2(p.exitCode() == 0, qPrintable(QString::fromUtf8(p.readAllStandardError())));
        QVERIFY2(out.contains(QLatin1String("would submit: sbatch --parsable --array=1-3")),
                 qPrintable(out));
        QVERIFY(out.contains(QLatin1String("--dependency=afterok:")));
        for (int i = 1; i <= 3; ++i)
            QVERIFY(QFile::exists(path(QStringLiteral("slurm-parts/part-%1.json").arg(i))));
        sameReport(path(QStringLiteral("slurm-report")));
    }
};

QTEST_GUILESS_MAIN(SweepShardCliTest)
#include "SweepShardCliTest.moc"
