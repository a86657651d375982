// koopman-cli control end to end (docs/control.md): a KLM fitted on an excitation session of
// each virtual arm (`simulate`, then `fit --save`) tracks every shipped reference of that arm
// with tracking NRMSE <= 0.10 and no late solve at Ts, and so does the finger's KBM; the NRMSE it
// prints is recomputed here from the recorded run file alone (outputs against the ref_ aux columns,
// t >= settle); the run's session.json entry says it was a control run with its model and weights;
// bad input is refused on one line naming what is wrong.
#include "CliRunner.h"
#include "TestSupport.h"

#include <QDir>
#include <QTemporaryDir>
#include <QtTest>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace {

struct Table {
    std::vector<std::string> header;
    std::vector<std::vector<double>> rows;
    [[nodiscard]] std::size_t column(const std::string& name) const {
        return std::size_t(std::find(header.begin(), header.end(), name) - header.begin());
    }
};

Table readCsv(const QString& path) {
    std::ifstream in(path.toStdString());
    Table t;
    std::string line;
    std::getline(in, line);
    std::stringstream head(line);
    for (std::string cell; std::getline(head, cell, ',');)
        t.header.push_back(cell);
    while (std::getline(in, line)) {
        std::stringstream row(line);
        std::vector<double> values;
        for (std::string cell; std::getline(row, cell, ',');)
            values.push_back(std::stod(cell));
        t.rows.push_back(values);
    }
    return t;
}

nlohmann::json readJson(const QString& path) {
    std::ifstream in(path.toStdString());
    return nlohmann::json::parse(in);
}

QString referenceFile(const char* name) {
    return QStringLiteral(KW_SOURCE_DIR "/resources/references/") + QString::fromLatin1(name);
}

/// METHOD.md §10 from the recorded run: per output RMSE(y − r) / (max r − min r) over the
/// rows with t >= settle, combined as sqrt(Σ²).
double trackingNrmse(const Table& run, const std::vector<std::string>& outputs, double settle) {
    double sum = 0.0;
    for (const std::string& o : outputs) {
        const std::size_t y = run.column(o), r = run.column("ref_" + o);
        double se = 0.0, lo = INFINITY, hi = -INFINITY;
        int count = 0;
        for (const auto& row : run.rows) {
            if (row[0] < settle - 1e-9)
                continue;
            se += (row[y] - row[r]) * (row[y] - row[r]);
            lo = std::min(lo, row[r]);
            hi = std::max(hi, row[r]);
            ++count;
        }
        const double nrmse = std::sqrt(se / count) / (hi - lo);
        sum += nrmse * nrmse;
    }
    return std::sqrt(sum);
}

} // namespace

class ControlCliTest : public QObject {
    Q_OBJECT

    QTemporaryDir dir_;

    QString path(const QString& name) const { return dir_.filePath(name); }

    /// An excitation session of the arm and a KLM (monomial, degree 2, d = 1) fitted on it.
    void fitModel(const QString& rig, const QString& model = QStringLiteral("linear")) {
        const QString session = path(rig + QStringLiteral("-excitation"));
        if (!QDir(session).exists()) {
            const kwtest::CliRun sim = kwtest::runKoopmanCli(
                {QStringLiteral("simulate"), rig, QStringLiteral("--out"), session}, 120000, false);
            QVERIFY2(sim.exitCode == 0, qPrintable(sim.err));
        }
        const kwtest::CliRun fit = kwtest::runKoopmanCli(
            {QStringLiteral("fit"), session, QStringLiteral("--model"), model,
             QStringLiteral("--basis"), QStringLiteral("monomial"), QStringLiteral("--degree"),
             QStringLiteral("2"), QStringLiteral("--save"),
             path(rig + QLatin1Char('-') + model + QStringLiteral(".json"))});
        QVERIFY2(fit.exitCode == 0, qPrintable(fit.err));
    }

private slots:
    void initTestCase() {
        QVERIFY(dir_.isValid());
        fitModel(QStringLiteral("soft2d"));
        fitModel(QStringLiteral("soft3d"));
        fitModel(QStringLiteral("soft2d"), QStringLiteral("bilinear"));
        fitModel(QStringLiteral("soft3d"), QStringLiteral("bilinear"));
    }

    void tracksTheShippedReferences_data() {
        QTest::addColumn<QString>("rig");
        QTest::addColumn<QString>("reference");
        QTest::addColumn<QString>("model");
        QTest::newRow("soft2d steps") << "soft2d"
                                      << "soft2d-steps.csv"
                                      << "linear";
        QTest::newRow("soft2d sine") << "soft2d"
                                     << "soft2d-sine.csv"
                                     << "linear";
        QTest::newRow("soft3d steps") << "soft3d"
                                      << "soft3d-steps.csv"
                                      << "linear";
        QTest::newRow("soft3d circle") << "soft3d"
                                       << "soft3d-circle.csv"
                                       << "linear";
        QTest::newRow("soft3d figure-eight") << "soft3d"
                                             << "soft3d-figure8.csv"
                                             << "linear";
        // The KBM by one SQP step a sample, its QPs by the dense interior point (QuickQP took up to 0.6 s
        // on the arm's, docs/control.md).
        QTest::newRow("soft3d figure-eight, KBM") << "soft3d"
                                                  << "soft3d-figure8.csv"
                                                  << "bilinear";
        QTest::newRow("soft2d steps, KBM") << "soft2d"
                                           << "soft2d-steps.csv"
                                           << "bilinear";
        QTest::newRow("soft2d sine, KBM") << "soft2d"
                                          << "soft2d-sine.csv"
                                          << "bilinear";
    }
    void tracksTheShippedReferences() {
        QFETCH(QString, rig);
        QFETCH(QString, reference);
        QFETCH(QString, model);
        const QString ref = referenceFile(qPrintable(reference));
        QVERIFY2(QFile::exists(ref), qPrintable(ref));
        const QString session = path(rig + QLatin1Char('-') + model + QStringLiteral("-control"));
        const QString run = QString(reference).remove(QStringLiteral(".csv"));
        const QString modelFile = path(rig + QLatin1Char('-') + model + QStringLiteral(".json"));
        const kwtest::CliRun control = kwtest::runKoopmanCli(
            {QStringLiteral("control"), modelFile, QStringLiteral("--virtual"), rig,
             QStringLiteral("--reference"), ref, QStringLiteral("--session"), session,
             QStringLiteral("--run"), run, QStringLiteral("--json")});
        QVERIFY2(control.exitCode == 0, qPrintable(control.err));
        const nlohmann::json out = nlohmann::json::parse(control.out.toStdString());
        qInfo("%s %s %s: tracking NRMSE %.4f, solve ms median %.3f p99 %.3f max %.3f, late %d",
              qPrintable(model), qPrintable(rig), qPrintable(reference),
              out.at("tracking_nrmse").get<double>(), out.at("solve_ms").at("median").get<double>(),
              out.at("solve_ms").at("p99").get<double>(),
              out.at("solve_ms").at("max").get<double>(), out.at("late_solves").get<int>());
        QCOMPARE(out.at("status").get<std::string>(), std::string("ok"));
        QVERIFY(out.at("tracking_nrmse").get<double>() <= 0.10);
        QCOMPARE(out.at("late_solves").get<int>(), 0);
        QVERIFY(out.at("solve_ms").at("median").get<double>() <= 5.0);

        // The run on disk: one row per reference row, the reference beside the outputs.
        const Table refRows = readCsv(ref);
        const Table recorded =
            readCsv(session + QStringLiteral("/runs/") + run + QStringLiteral(".csv"));
        QCOMPARE(out.at("samples").get<std::size_t>(), refRows.rows.size());
        QCOMPARE(recorded.rows.size(), refRows.rows.size());
        std::vector<std::string> outputs(refRows.header.begin() + 1, refRows.header.end());
        for (std::size_t k = 0; k < refRows.rows.size(); ++k)
            for (std::size_t j = 0; j < outputs.size(); ++j)
                QCOMPARE(recorded.rows[k][recorded.column("ref_" + outputs[j])],
                         refRows.rows[k][j + 1]);
        const auto perOutput = out.at("tracking_nrmse_per_output");
        QCOMPARE(perOutput.size(), outputs.size());
        KW_EXPECT_NEAR(out.at("tracking_nrmse").get<double>(),
                       trackingNrmse(recorded, outputs, 10.0), 1e-9);

        // session.json says it was a control run, with what.
        const nlohmann::json s = readJson(session + QStringLiteral("/session.json"));
        const auto entry =
            std::find_if(s.at("runs").begin(), s.at("runs").end(), [&](const nlohmann::json& r) {
                return r.at("name") == run.toStdString();
            });
        QVERIFY(entry != s.at("runs").end());
        const nlohmann::json& rec = entry->at("recording");
        QCOMPARE(rec.at("kind").get<std::string>(), std::string("control"));
        QCOMPARE(rec.at("complete").get<bool>(), true);
        QCOMPARE(rec.at("control").at("model").get<std::string>(), modelFile.toStdString());
        QCOMPARE(rec.at("control").at("horizon").get<int>(), 10);
        QCOMPARE(rec.at("control").at("r").at(0).get<double>(), 0.01);
        KW_EXPECT_NEAR(rec.at("control").at("tracking_nrmse").get<double>(),
                       out.at("tracking_nrmse").get<double>(), 1e-15);
        // And the session opens as one.
        const kwtest::CliRun open =
            kwtest::runKoopmanCli({QStringLiteral("session"), session}, 120000, false);
        QVERIFY2(open.exitCode == 0, qPrintable(open.err));
    }

    void generatedReferencesAreTrackedAndKeptInsideTheTrainingRange_data() {
        QTest::addColumn<QString>("rig");
        QTest::addColumn<QString>("shape");
        QTest::newRow("soft2d steps") << "soft2d" << "steps";
        QTest::newRow("soft2d sine") << "soft2d" << "sine";
        QTest::newRow("soft3d circle") << "soft3d" << "circle";
        QTest::newRow("soft3d figure-eight") << "soft3d" << "figure8";
    }
    void generatedReferencesAreTrackedAndKeptInsideTheTrainingRange() {
        // `reference` with its defaults, for a model fitted on an excitation run of the arm:
        // inside the range the model saw, no warning, and `control` tracks it as well as the
        // shipped references.
        QFETCH(QString, rig);
        QFETCH(QString, shape);
        const QString model = path(rig + QStringLiteral("-linear.json"));
        const QString ref = path(rig + QLatin1Char('-') + shape + QStringLiteral("-made.csv"));
        const kwtest::CliRun made = kwtest::runKoopmanCli(
            {QStringLiteral("reference"), model, QStringLiteral("--shape"), shape,
             QStringLiteral("--out"), ref, QStringLiteral("--json")});
        QVERIFY2(made.exitCode == 0, qPrintable(made.err));
        QVERIFY2(made.err.isEmpty(), qPrintable(made.err));
        const nlohmann::json info = nlohmann::json::parse(made.out.toStdString());
        QCOMPARE(info.at("samples").get<int>(), 700); // (10 s settle + 60 s) at 0.1 s
        QVERIFY(info.at("warnings").empty());
        const Table rows = readCsv(ref);
        const nlohmann::json scaling = readJson(model).at("scaling").at("outputs");
        for (std::size_t j = 1; j < rows.header.size(); ++j) {
            const double c = scaling.at(j - 1).at("center"), h = scaling.at(j - 1).at("half");
            for (const auto& row : rows.rows)
                QVERIFY(std::abs(row[j] - c) <= 0.5 * h + 1e-9);
        }
        const kwtest::CliRun control = kwtest::runKoopmanCli(
            {QStringLiteral("control"), model, QStringLiteral("--virtual"), rig,
             QStringLiteral("--reference"), ref, QStringLiteral("--session"),
             path(rig + QStringLiteral("-made-control")), QStringLiteral("--run"), shape,
             QStringLiteral("--json")});
        QVERIFY2(control.exitCode == 0, qPrintable(control.err));
        const nlohmann::json out = nlohmann::json::parse(control.out.toStdString());
        qInfo("%s %s generated: tracking NRMSE %.4f, late %d", qPrintable(rig), qPrintable(shape),
              out.at("tracking_nrmse").get<double>(), out.at("late_solves").get<int>());
        QVERIFY(out.at("tracking_nrmse").get<double>() <= 0.10);
        QCOMPARE(out.at("late_solves").get<int>(), 0);
    }

    void aReferenceLeavingTheTrainingRangeIsWarnedAndClipped() {
        const QString model = path(QStringLiteral("soft2d-linear.json"));
        const nlohmann::json range = readJson(model).at("scaling").at("outputs").at(0);
        const double hi = range.at("center").get<double>() + range.at("half").get<double>();
        const QString ref = path(QStringLiteral("too-far.csv"));
        const QStringList args{QStringLiteral("reference"), model, QStringLiteral("--shape"),
                               QStringLiteral("sine"), QStringLiteral("--amplitude"),
                               QStringLiteral("80"), QStringLiteral("--out"), ref};
        const kwtest::CliRun clipped = kwtest::runKoopmanCli(args);
        QVERIFY2(clipped.exitCode == 0, qPrintable(clipped.err));
        QVERIFY2(clipped.err.contains("warning: output 'angle' leaves the range") &&
                     clipped.err.contains("clipped to the range"),
                 qPrintable(clipped.err));
        double top = -INFINITY;
        for (const auto& row : readCsv(ref).rows)
            top = std::max(top, row[1]);
        KW_EXPECT_NEAR(top, hi, 1e-6);
        const kwtest::CliRun kept =
            kwtest::runKoopmanCli(QStringList(args) << QStringLiteral("--allow-outside"));
        QVERIFY2(kept.err.contains("kept as asked"), qPrintable(kept.err));
        top = -INFINITY;
        for (const auto& row : readCsv(ref).rows)
            top = std::max(top, row[1]);
        QVERIFY(top > hi + 1.0);
        // A circle needs two outputs; the finger has one.
        const kwtest::CliRun circle = kwtest::runKoopmanCli(
            {QStringLiteral("reference"), model, QStringLiteral("--shape"),
             QStringLiteral("circle"), QStringLiteral("--out"), ref});
        QCOMPARE(circle.exitCode, 2);
        QVERIFY2(circle.err.contains("two different outputs"), qPrintable(circle.err));
    }

    void outputBoundsKeepTheFingerBelowTheSinesCrest() {
        // soft2d-sine asks 20…70°; --y-max 60 must keep the measured angle near 60 (soft bounds
        // on the model's prediction: the finger overshoots them by the model's error only),
        // where the unbounded run goes past 68.
        const QString ref = referenceFile("soft2d-sine.csv");
        const auto run = [&](const QString& name, const QStringList& extra) {
            const kwtest::CliRun r = kwtest::runKoopmanCli(
                QStringList{QStringLiteral("control"), path(QStringLiteral("soft2d-linear.json")),
                            QStringLiteral("--virtual"), QStringLiteral("soft2d"),
                            QStringLiteral("--reference"), ref, QStringLiteral("--session"),
                            path(QStringLiteral("bounded")), QStringLiteral("--run"), name,
                            QStringLiteral("--json")}
                << extra);
            double top = -INFINITY;
            const Table recorded =
                readCsv(path(QStringLiteral("bounded/runs/")) + name + QStringLiteral(".csv"));
            for (const auto& row : recorded.rows)
                if (row[0] >= 10.0)
                    top = std::max(top, row[recorded.column("angle")]);
            return std::make_pair(r, top);
        };
        const auto open = run(QStringLiteral("open"), {});
        QVERIFY2(open.first.exitCode == 0, qPrintable(open.first.err));
        QVERIFY(open.second > 68.0);
        const auto bounded =
            run(QStringLiteral("capped"), {QStringLiteral("--y-max"), QStringLiteral("60")});
        QVERIFY2(bounded.first.exitCode == 0, qPrintable(bounded.first.err));
        qInfo("highest angle after settling: %.2f unbounded, %.2f with --y-max 60", open.second,
              bounded.second);
        QVERIFY(bounded.second <= 62.5);
        const nlohmann::json out = nlohmann::json::parse(bounded.first.out.toStdString());
        QCOMPARE(out.at("late_solves").get<int>(), 0);
        const nlohmann::json s = readJson(path(QStringLiteral("bounded/session.json")));
        const nlohmann::json& control = s.at("runs").back().at("recording").at("control");
        KW_EXPECT_NEAR(control.at("output_max").at(0).get<double>(), 60.0, 1e-9);
        QVERIFY(control.at("output_min").at(0).is_null());
        // Bounds for two outputs on a one-output model: refused, naming the counts.
        const auto wrong = run(QStringLiteral("wrong"), {QStringLiteral("--y-max"),
                                                        QStringLiteral("60,70")});
        QCOMPARE(wrong.first.exitCode, 2);
        QVERIFY2(wrong.first.err.contains("2 values for the model's 1 outputs"),
                 qPrintable(wrong.first.err));
    }

    void durationHoldsTheReferencesLastValue() {
        // --duration past the reference's end: the run is that long, and the reference it
        // recorded (and tracked) holds the last row's value (METHOD.md §10).
        const QString ref = referenceFile("soft2d-sine.csv");
        const QString session = path(QStringLiteral("duration"));
        const kwtest::CliRun r = kwtest::runKoopmanCli(
            {QStringLiteral("control"), path(QStringLiteral("soft2d-linear.json")),
             QStringLiteral("--virtual"), QStringLiteral("soft2d"), QStringLiteral("--reference"),
             ref, QStringLiteral("--session"), session, QStringLiteral("--run"),
             QStringLiteral("longer"), QStringLiteral("--duration"), QStringLiteral("90"),
             QStringLiteral("--settle"), QStringLiteral("20"), QStringLiteral("--json")});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const nlohmann::json out = nlohmann::json::parse(r.out.toStdString());
        QCOMPARE(out.at("samples").get<int>(), 900);
        const Table refRows = readCsv(ref);
        const Table recorded = readCsv(session + QStringLiteral("/runs/longer.csv"));
        QCOMPARE(recorded.rows.size(), std::size_t(900));
        const std::size_t column = recorded.column("ref_angle");
        for (std::size_t k = refRows.rows.size(); k < recorded.rows.size(); ++k)
            QCOMPARE(recorded.rows[k][column], refRows.rows.back()[1]);
        KW_EXPECT_NEAR(out.at("tracking_nrmse").get<double>(),
                       trackingNrmse(recorded, {"angle"}, 20.0), 1e-9);
    }

    void refusesWhatItCanNotDo_data() {
        QTest::addColumn<QStringList>("change");
        QTest::addColumn<QString>("mentions");
        // (The rig on a port itself: tests/app/serial/ControlPortCliTest.cpp.)
        QTest::newRow("port and virtual") << QStringList{"--port", "/dev/null"} << "one of";
        QTest::newRow("nonlinear model")
            << QStringList{"model=soft2d-nonlinear.json"} << "nonlinear in u";
        QTest::newRow("wrong rig") << QStringList{"--virtual", "soft3d"} << "channel";
        QTest::newRow("unknown rig") << QStringList{"--virtual", "soft9d"} << "soft9d";
        QTest::newRow("excitation session")
            << QStringList{"session=soft2d-excitation"} << "session.json";
        QTest::newRow("reference of the other arm")
            << QStringList{"reference=soft3d-circle.csv"} << "row 1";
        QTest::newRow("bad qp") << QStringList{"--qp", "simplex"} << "quickqp";
    }
    void refusesWhatItCanNotDo() {
        QFETCH(QStringList, change);
        QFETCH(QString, mentions);
        fitModel(QStringLiteral("soft2d"), QStringLiteral("nonlinear"));
        QString model = path(QStringLiteral("soft2d-linear.json"));
        QString reference = referenceFile("soft2d-sine.csv");
        QString session = path(QStringLiteral("refused"));
        QStringList extra;
        for (const QString& c : change) {
            if (c.startsWith(QStringLiteral("model=")))
                model = path(c.mid(6));
            else if (c.startsWith(QStringLiteral("reference=")))
                reference = referenceFile(qPrintable(c.mid(10)));
            else if (c.startsWith(QStringLiteral("session=")))
                session = path(c.mid(8));
            else
                extra << c;
        }
        QStringList args{QStringLiteral("control"),     model,
                         QStringLiteral("--reference"), reference,
                         QStringLiteral("--session"),   session,
                         QStringLiteral("--run"),       QStringLiteral("refused")};
        if (!extra.contains(QStringLiteral("--virtual")))
            args << QStringLiteral("--virtual") << QStringLiteral("soft2d");
        args << extra;
        const kwtest::CliRun r = kwtest::runKoopmanCli(args);
        QVERIFY(!r.crashed && !r.timedOut);
        QVERIFY2(r.exitCode != 0, qPrintable(r.out));
        QCOMPARE(r.errLines().size(), 1);
        QVERIFY2(r.err.contains(mentions), qPrintable(r.err));
        // Nothing was recorded into the excitation session.
        const nlohmann::json s = readJson(path(QStringLiteral("soft2d-excitation/session.json")));
        QCOMPARE(s.at("runs").size(), std::size_t(1));
    }
};

QTEST_GUILESS_MAIN(ControlCliTest)
#include "ControlCliTest.moc"
