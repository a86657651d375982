// The whole report folder from a real sweep of the conformance session: every file, PNGs
// that decode at the right size, PDFs, the tables' headers and rows, results.csv columns,
// results.json with provenance (hashes of the session files).
#include "TestSupport.h"

#include "report/ReportWriter.h"
#include "report/SweepTables.h"

#include "koopman/Error.h"
#include "koopman/data/SessionIo.h"
#include "koopman/evaluation/Sweep.h"
#include "registry/PluginRegistry.h"

#include <QCryptographicHash>
#include <QImage>
#include <QTemporaryDir>
#include <QtTest>

#include <algorithm>
#include <fstream>
#include <memory>
#include <sstream>

namespace {

std::string readText(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

} // namespace

class ReportWriterTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;
    koopman::Session session_;
    koopman::SweepResult result_;
    QTemporaryDir dir_;
    kw::ReportFiles files_;

    std::filesystem::path file(const std::string& name) const { return files_.folder / name; }

private slots:
    void initTestCase() {
        registry_ = std::make_unique<kw::PluginRegistry>(QStringList{QStringLiteral(KW_PLUGIN_DIR)});
        registry_->load();
        for (const char* id : {"monomial", "hermite"})
            if (!registry_->basis(id))
                QSKIP("the basis plugins are not built");
        for (const char* id : {"linear", "nonlinear", "ssm"})
            if (!registry_->model(id))
                QSKIP("the model plugins are not built");
        session_ = koopman::loadSession(kwtest::dataDir() / "conformance" / "pendulum-session");
        koopman::SweepRequest r;
        r.bases = {"monomial", "hermite"};
        r.models = {"linear", "nonlinear"};
        r.degreeFrom = 1;
        r.degreeTo = 2;
        r.ssmBaseline = true;
        r.jobs = 2;
        result_ = koopman::runSweep(session_, r, registry_->lookup());
        QVERIFY(dir_.isValid());
        kw::ReportOptions options;
        options.folder = std::filesystem::path(dir_.path().toStdString()) / "report";
        options.commandLine = "koopman-cli sweep pendulum-session --bases monomial,hermite";
        options.figureWidth = 800;
        options.figureHeight = 480;
        files_ = kw::writeReport(result_, session_, options);
    }

    void everyFileIsWritten() {
        for (const char* name :
             {"results.json", "results.csv", "tables.md", "tables.tex", "fig-modeling-nrmse-d1.png",
              "fig-modeling-nrmse-d1.pdf", "fig-prediction-nrmse-d1.png", "fig-prediction-nrmse-d1.pdf",
              "fig-traces-klm.png", "fig-traces-klm.pdf", "fig-traces-knm.png", "fig-traces-knm.pdf",
              "fig-traces-ssm.png", "fig-traces-ssm.pdf"}) {
            QVERIFY2(std::filesystem::exists(file(name)), name);
            QVERIFY2(std::find(files_.files.begin(), files_.files.end(), file(name)) !=
                         files_.files.end(), name);
        }
    }

    void analysisFiguresOfTheBestLinearModels() {
        // Poles and Bode of the best KLM and of the SSM (docs/analysis.md); the KNM has no
        // state matrix, so neither.
        for (const char* name : {"fig-poles-klm.png", "fig-poles-klm.pdf", "fig-bode-klm.png",
                                 "fig-bode-klm.pdf", "fig-poles-ssm.png", "fig-bode-ssm.png"}) {
            QVERIFY2(std::filesystem::exists(file(name)), name);
            QVERIFY2(std::find(files_.files.begin(), files_.files.end(), file(name)) !=
                         files_.files.end(), name);
        }
        QVERIFY(!std::filesystem::exists(file("fig-poles-knm.png")));
        QVERIFY(!std::filesystem::exists(file("fig-bode-knm.png")));
        const QImage bode(QString::fromStdString(file("fig-bode-klm.png").string()));
        QCOMPARE(bode.size(), QSize(800, 720));
    }

    void pngsDecodeAtTheirSize() {
        for (const char* name : {"fig-modeling-nrmse-d1.png", "fig-prediction-nrmse-d1.png"}) {
            const QImage image(QString::fromStdString(file(name).string()));
            QVERIFY2(!image.isNull(), name);
            QCOMPARE(image.size(), QSize(800, 480));
        }
        // Trace figures: half the height for the title and axes, half per output (one here).
        const QImage traces(QString::fromStdString(file("fig-traces-klm.png").string()));
        QCOMPARE(traces.size(), QSize(800, 480));
    }

    void pdfsArePdfs() {
        for (const auto& f : files_.files)
            if (f.extension() == ".pdf")
                QVERIFY2(readText(f).rfind("%PDF-", 0) == 0, f.c_str());
    }

    void tablesMarkdownHasThePapersTables() {
        const QString md = QString::fromStdString(readText(file("tables.md")));
        QVERIFY(md.contains("**Table 2/5 (d = 1).**"));
        QVERIFY(md.contains("**Table 3/6 (d = 1).**"));
        QVERIFY(md.contains("**Table 4/7 (d = 1).**"));
        QVERIFY(md.contains("**Table 8 (d = 1).**"));
        QVERIFY(md.contains("| basis | KLM ρ | KLM N_h | KLM N | KNM ρ | KNM N_h | KNM N |"));
        QVERIFY(md.contains("| basis | KLM NRMSE | KLM improvement | KNM NRMSE | KNM improvement |"));
        // The monomial row of the dimensions table, at each model's best degree: p = 4 for
        // KLM (q = n(d+1) + md = 4), q + m = 6 for KNM; N_h = C(p+ρ, ρ) − 1, N = N_h + 1.
        const auto* klm = result_.bestOf("monomial", "linear", 1);
        const auto* knm = result_.bestOf("monomial", "nonlinear", 1);
        QVERIFY(klm && knm);
        const auto nh = [](int p, int rho) { return rho == 1 ? p : (p + 2) * (p + 1) / 2 - 1; };
        const QString row = QString("| monomial | %1 | %2 | %3 | %4 | %5 | %6 |")
                                .arg(klm->degree).arg(nh(4, klm->degree)).arg(nh(4, klm->degree) + 1)
                                .arg(knm->degree).arg(nh(6, knm->degree)).arg(nh(6, knm->degree) + 1);
        QVERIFY2(md.contains(row), qPrintable(row));
        QVERIFY(md.contains("| SSM (n_x = "));
        QVERIFY(md.contains("## Provenance"));
    }

    void tablesTexIsLatex() {
        const QString tex = QString::fromStdString(readText(file("tables.tex")));
        QCOMPARE(tex.count("\\begin{table}"), 4);
        QCOMPARE(tex.count("\\begin{table}"), tex.count("\\end{table}"));
        QVERIFY(tex.contains("KLM N\\_h"));
    }

    void resultsCsvHasOneRowPerCell() {
        std::istringstream in(readText(file("results.csv")));
        std::string header;
        std::getline(in, header);
        QVERIFY(QString::fromStdString(header).startsWith(
            "basis,model,degree,delays,best,status,reason,basis_dim,lifted_dim,regressor_dim,order,"
            "validation_status,validation_nrmse,validation_nrmse_y,validation_samples,"
            "train_status,train_nrmse,train_nrmse_y,train_samples,"));
        int rows = 0;
        for (std::string line; std::getline(in, line);)
            ++rows;
        QCOMPARE(rows, int(result_.cells.size()));
    }

    void resultsJsonCarriesProvenance() {
        const auto j = nlohmann::json::parse(readText(file("results.json")));
        QCOMPARE(j["results"].size(), result_.cells.size());
        const auto& p = j["provenance"];
        QVERIFY(!p["workbench_version"].get<std::string>().empty());
        QVERIFY(!p["commit"].get<std::string>().empty());
        QCOMPARE(p["command_line"].get<std::string>(),
                 std::string("koopman-cli sweep pendulum-session --bases monomial,hermite"));
        QCOMPARE(p["seeds"]["basis"].get<int>(), 0);
        QCOMPARE(p["session_files"].size(), std::size_t(3)); // session.json + two runs
        for (const auto& f : p["session_files"]) {
            QFile in(QString::fromStdString(f["path"].get<std::string>()));
            QVERIFY(in.open(QIODevice::ReadOnly));
            QCOMPARE(f["sha256"].get<std::string>(),
                     QCryptographicHash::hash(in.readAll(), QCryptographicHash::Sha256).toHex().toStdString());
        }
    }

    void aNewReportReplacesTheOldOneWhole() {
        // Before, the old sweep's figures stayed beside the new results.
        namespace fs = std::filesystem;
        const fs::path folder = fs::path(dir_.path().toStdString()) / "again";
        kw::ReportOptions options;
        options.folder = folder;
        options.figures = false;
        (void)kw::writeReport(result_, session_, options);
        {
            std::ofstream stale(folder / "fig-traces-old-model.png");
            stale << "an older sweep's figure";
        }
        const kw::ReportFiles again = kw::writeReport(result_, session_, options);
        QCOMPARE(again.folder, folder);
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(folder))
            names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        QCOMPARE(names, (std::vector<std::string>{"results.csv", "results.json", "tables.md",
                                                  "tables.tex"}));
        for (const auto& f : again.files)
            QVERIFY2(fs::exists(f) && f.parent_path() == folder, f.c_str());
        // No temporary is left beside it.
        for (const auto& e : fs::directory_iterator(folder.parent_path()))
            QVERIFY2(e.path().filename().string().find(".report-") == std::string::npos,
                     e.path().c_str());

        // A folder holding anything else is never swapped away.
        const fs::path mine = fs::path(dir_.path().toStdString()) / "mine";
        fs::create_directories(mine);
        {
            std::ofstream notes(mine / "notes.txt");
            notes << "mine";
        }
        options.folder = mine;
        QString error;
        try {
            (void)kw::writeReport(result_, session_, options);
        } catch (const koopman::InputError& e) {
            error = QString::fromStdString(e.what());
        }
        QVERIFY2(error.contains("holds 'notes.txt', which is not a report's"), qPrintable(error));
        QVERIFY(fs::exists(mine / "notes.txt"));
        QVERIFY(!fs::exists(mine / "results.json"));
    }
};

QTEST_MAIN(ReportWriterTest)
#include "ReportWriterTest.moc"
