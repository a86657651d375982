// The paper's tables and results.csv from a hand-made sweep: exact cells (best degree,
// dimensions, NRMSE, improvement over the SSM, statuses in place of numbers), Markdown and
// LaTeX rendering with escaping.
#include "SyntheticSweep.h"
#include "TestSupport.h"

#include "report/HealthTable.h"
#include "report/ResultsCsv.h"
#include "report/SweepTables.h"
#include "report/Table.h"

#include <QtTest>

#include <sstream>

namespace {

using Row = std::vector<std::string>;

/// Splits one CSV line, honouring "quoted, fields" with doubled quotes.
Row splitCsvLine(const std::string& line) {
    Row out(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
            out.back() += '"';
            ++i;
        } else if (c == '"') {
            quoted = !quoted;
        } else if (c == ',' && !quoted) {
            out.emplace_back();
        } else {
            out.back() += c;
        }
    }
    return out;
}

std::vector<Row> parseCsv(const std::string& text) {
    std::vector<Row> rows;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        rows.push_back(splitCsvLine(line));
    return rows;
}

QString join(const Row& row) {
    QStringList l;
    for (const auto& s : row)
        l << QString::fromStdString(s);
    return l.join(QLatin1Char('|'));
}

} // namespace

class ReportTablesTest : public QObject {
    Q_OBJECT
private slots:
    void dimensionsAtTheBestDegree() {
        const auto t = kw::dimensionsTable(kwtest::syntheticSweep(), 1);
        QCOMPARE(join(t.header), QStringLiteral("basis|KLM ρ|KLM N_h|KLM N|KBM ρ|KBM N_h|KBM N"));
        QCOMPARE(t.rows.size(), std::size_t(2));
        QCOMPARE(join(t.rows[0]), QStringLiteral("monomial|2|14|15|—|—|—"));
        QCOMPARE(join(t.rows[1]), QStringLiteral("hermite|2|14|15|—|—|—"));
        QVERIFY(QString::fromStdString(t.caption).contains("best degree"));
    }

    void modelingNrmseAndImprovement() {
        const auto t = kw::nrmseTable(kwtest::syntheticSweep(), 1, false);
        QCOMPARE(join(t.header),
                 QStringLiteral("basis|KLM NRMSE|KLM improvement|KBM NRMSE|KBM improvement"));
        QCOMPARE(t.rows.size(), std::size_t(3));
        // (0.2 − 0.1)/0.2 = +50 %, (0.2 − 0.3)/0.2 = −50 %.
        QCOMPARE(join(t.rows[0]), QStringLiteral("monomial|0.1|+50.0 %|no degree validated|—"));
        QCOMPARE(join(t.rows[1]), QStringLiteral("hermite|0.3|-50.0 %|no degree validated|—"));
        QCOMPARE(join(t.rows[2]), QStringLiteral("SSM (n_x = 3)|0.2|reference||"));
    }

    void predictionShowsDivergedNotANumber() {
        const auto t = kw::nrmseTable(kwtest::syntheticSweep(), 1, true);
        // (0.4 − 0.2)/0.4 = +50 %; the diverged test run has no number and no improvement.
        QCOMPARE(join(t.rows[0]), QStringLiteral("monomial|0.2|+50.0 %|no degree validated|—"));
        QCOMPARE(join(t.rows[1]), QStringLiteral("hermite|diverged|—|no degree validated|—"));
        QCOMPARE(join(t.rows[2]), QStringLiteral("SSM (n_x = 3)|0.4|reference||"));
        for (const auto& row : t.rows)
            for (const auto& cell : row)
                QVERIFY(QString::fromStdString(cell).toLower().indexOf("nan") < 0);
    }

    void degreeTableMonomialAgainstHermite() {
        const auto t = kw::degreeTable(kwtest::syntheticSweep(), 1);
        QVERIFY(t.has_value());
        QCOMPARE(join(t->header), QStringLiteral("model|ρ|monomial modeling|hermite modeling|"
                                                 "monomial prediction|hermite prediction"));
        // Degrees 1–2 were swept, so only ρ = 2 of the paper's 2–5, once per model.
        QCOMPARE(t->rows.size(), std::size_t(2));
        QCOMPARE(join(t->rows[0]), QStringLiteral("KLM|2|0.1*|0.3*|0.2*|diverged*"));
        QCOMPARE(join(t->rows[1]), QStringLiteral("KBM|2|refused|refused|refused|refused"));
    }

    void noDegreeTableWithoutHermite() {
        auto r = kwtest::syntheticSweep();
        r.request.bases = {"monomial"};
        QVERIFY(!kw::degreeTable(r, 1).has_value());
        QCOMPARE(kw::sweepTables(r).size(), std::size_t(3));
        QCOMPARE(kw::sweepTables(kwtest::syntheticSweep()).size(), std::size_t(4));
    }

    // A cell whose fit has health warnings (docs/health.md) gets a row in the report's Health
    // table and its words in results.csv; a sweep without any has no such table.
    void healthWarningsAreTabled() {
        auto r = kwtest::syntheticSweep();
        QVERIFY(!kw::healthTable(r).has_value());
        koopman::FitHealth h;
        h.regression = koopman::RegressionHealth{10, 210, 10, 3.5e13, std::nullopt, "kernel",
                                                 200, {"column 11"}, 0, {}};
        h.stability = koopman::StabilityHealth{"A", 1.25, 1, ""};
        h.warnings = {"interpolating fit: 10 snapshot pairs for 210 regressor columns",
                      "unstable model: spectral radius 1.25"};
        r.cells[2].outcome.health = h;
        const auto t = kw::healthTable(r);
        QVERIFY(t.has_value());
        QCOMPARE(t->rows.size(), std::size_t(1));
        QCOMPARE(t->rows[0][0], r.cells[2].label());
        QCOMPARE(t->rows[0][1], std::string("10 / 210"));
        QCOMPARE(t->rows[0][2], std::string("3.5e+13"));
        QCOMPARE(t->rows[0][3], std::string("1.25"));
        QVERIFY(t->rows[0][4].find("interpolating fit") != std::string::npos);
        QCOMPARE(kw::sweepTables(r).back().id, std::string("Health"));
        const auto rows = parseCsv(kw::resultsCsv(r, kwtest::syntheticSession()));
        const auto& last = rows[3];
        QCOMPARE(last[last.size() - 6], std::string("10"));
        QCOMPARE(last[last.size() - 2], std::string("1"));
        QVERIFY(last.back().find("; unstable model") != std::string::npos);
    }

    void markdownRendering() {
        kw::Table t{"Table 9", "A caption.", {"basis", "a|b"}, {{"monomial", "1"}}};
        QCOMPARE(QString::fromStdString(kw::toMarkdown(t)),
                 QStringLiteral("**Table 9.** A caption.\n\n| basis | a\\|b |\n| :--- | ---: |\n"
                                "| monomial | 1 |\n"));
    }

    void latexRenderingEscapes() {
        kw::Table t{"Table 3", "N_h at ρ, 50 % & more", {"basis", "KLM N_h"}, {{"sparse_fourier", "#1"}}};
        const QString tex = QString::fromStdString(kw::toLatex(t));
        QVERIFY2(tex.contains("\\caption{Table 3. N\\_h at $\\rho$, 50 \\% \\& more}"), qPrintable(tex));
        QVERIFY(tex.contains("\\begin{tabular}{lr}"));
        QVERIFY(tex.contains("basis & KLM N\\_h \\\\"));
        QVERIFY(tex.contains("sparse\\_fourier & \\#1 \\\\"));
        QCOMPARE(tex.count("\\hline"), 3);
    }

    void resultsCsvColumnsAndRows() {
        const auto r = kwtest::syntheticSweep();
        const auto rows = parseCsv(kw::resultsCsv(r, kwtest::syntheticSession()));
        QCOMPARE(rows.size(), r.cells.size() + 1);
        QCOMPARE(join(rows[0]),
                 QStringLiteral("basis|model|degree|delays|best|status|reason|basis_dim|lifted_dim|"
                                "regressor_dim|order|validation_status|validation_nrmse|"
                                "validation_nrmse_y|validation_samples|train_status|train_nrmse|"
                                "train_nrmse_y|train_samples|test_status|test_nrmse|test_nrmse_y|"
                                "test_samples|improvement_train|improvement_test|fit_seconds|"
                                "health_rank|health_columns|health_condition_number|"
                                "health_spectral_radius|health_modes_outside|health_warnings"));
        for (const auto& row : rows)
            QCOMPARE(row.size(), rows[0].size());
        QCOMPARE(join(rows[2]),
                 QStringLiteral("monomial|linear|2|1|true|ok||14|15|17||ok|0.15|0.15|"
                                "20|ok|0.1|0.1|90|ok|0.2|0.2|40|0.5|0.5|0.0||||||"));
        // A refused cell: its reason (quoted: it has a comma), empty numbers, never "nan".
        QCOMPARE(join(rows[4]), QStringLiteral("monomial|bilinear|2|1|false|refused|needs 9 GiB, "
                                               "has 1 GiB|14|15|17||refused||||refused||||"
                                               "refused||||||0.0||||||"));
        // The SSM: no degree, its order, no improvement over itself.
        QCOMPARE(rows[6][1], std::string("ssm"));
        QCOMPARE(rows[6][2], std::string());
        QCOMPARE(rows[6][10], std::string("3"));
        QCOMPARE(rows[6][23], std::string());
    }
};

QTEST_GUILESS_MAIN(ReportTablesTest)
#include "ReportTablesTest.moc"
