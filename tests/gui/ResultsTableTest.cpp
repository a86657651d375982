// The Results table reads on a laptop screen and exports what it shows (issue 13 item 4):
// Status is one word with the full reason as its tooltip, so Best and Time stay on screen;
// no header is cut ("Prediction NRMSE", not "Prediction NRMSI"); CSV and JSON exports come
// out in the order shown (sorted), and the JSON holds numbers as numbers, null where none.
#include "gui/ResultsExport.h"
#include "gui/panels/ResultsPanel.h"

#include <QFile>
#include <QHeaderView>
#include <QStandardItemModel>
#include <QTableView>
#include <QTemporaryDir>
#include <QtTest>
#include <nlohmann/json.hpp>

#include <memory>

namespace {

std::shared_ptr<koopman::FitOutcome> fit(std::optional<double> test, int degree) {
    auto o = std::make_shared<koopman::FitOutcome>();
    o->config.model = "nonlinear";
    o->config.basis = "monomial";
    o->config.basisParams = {{"degree", degree}};
    o->config.delays = 1;
    o->test.nrmse = test;
    o->train.nrmse = test ? std::optional<double>(*test / 2) : std::nullopt;
    o->fitSeconds = 0.25 * degree;
    return o;
}

std::shared_ptr<koopman::FitOutcome> refused(const std::string& reason) {
    auto o = fit(std::nullopt, 9);
    o->status = koopman::FitStatus::Refused;
    o->train.status = o->test.status = koopman::FitStatus::Refused;
    o->reason = reason;
    return o;
}

const std::string kLongReason =
    "the Gram matrix of the lifted regressor would need 412.7 GB, above the memory limit "
    "(70% of MemAvailable, 11.2 GB); lower the degree rho, the delays d, or use the kernel "
    "route, which never forms the N x N Gram matrix, or raise --max-memory";

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

} // namespace

class ResultsTableTest : public QObject {
    Q_OBJECT
private slots:
    void statusIsOneWordAndTheReasonItsTooltip() {
        kw::ResultsPanel panel;
        panel.resize(1366, 300);
        panel.show();
        panel.addFit(fit(0.12, 2), {nullptr, QStringLiteral("pendulum"), QStringLiteral("/data/pendulum")});
        panel.addFit(refused(kLongReason), {nullptr, QStringLiteral("pendulum"), QStringLiteral("/data/pendulum")});
        const QStandardItem* status = panel.model()->item(1, kw::ResultsPanel::Status);
        QCOMPARE(status->text(), QStringLiteral("refused"));
        QVERIFY2(status->toolTip().contains(QString::fromStdString(kLongReason)), qPrintable(status->toolTip()));
        QCOMPARE(panel.model()->item(0, kw::ResultsPanel::Status)->text(), QStringLiteral("ok"));
        // Best and Time are still inside a 1366-pixel table.
        const QHeaderView* header = panel.view()->horizontalHeader();
        for (int c : {int(kw::ResultsPanel::Best), int(kw::ResultsPanel::Seconds)})
            QVERIFY2(header->sectionViewportPosition(c) + header->sectionSize(c) <= panel.view()->viewport()->width(),
                     qPrintable(QStringLiteral("column %1 ends at %2 of %3")
                                    .arg(c)
                                    .arg(header->sectionViewportPosition(c) + header->sectionSize(c))
                                    .arg(panel.view()->viewport()->width())));
        // Every row names the session it came from.
        QCOMPARE(panel.model()->item(1, kw::ResultsPanel::Session)->text(), QStringLiteral("pendulum"));
        QCOMPARE(panel.model()->horizontalHeaderItem(kw::ResultsPanel::Session)->text(), QStringLiteral("Session"));
    }

    void noHeaderIsCut() {
        kw::ResultsPanel panel;
        panel.resize(1800, 300);
        panel.show();
        const QHeaderView* header = panel.view()->horizontalHeader();
        auto check = [&](const char* when) {
            for (int c = 0; c < kw::ResultsPanel::ColumnCount; ++c)
                QVERIFY2(header->sectionSize(c) >= header->sectionSizeHint(c),
                         qPrintable(QStringLiteral("%1: '%2' is %3 px wide, needs %4")
                                        .arg(QLatin1String(when),
                                             panel.model()->horizontalHeaderItem(c)->text())
                                        .arg(header->sectionSize(c))
                                        .arg(header->sectionSizeHint(c))));
        };
        check("empty table");
        panel.addFit(fit(0.12, 2));
        check("one row");
    }

    void exportsFollowTheShownOrderWithNumbersAsNumbers() {
        kw::ResultsPanel panel;
        panel.addFit(fit(0.3, 3));
        panel.addFit(fit(0.1, 1));
        panel.addFit(refused("over the limit"));
        panel.addFit(fit(0.2, 2));
        panel.view()->sortByColumn(kw::ResultsPanel::Prediction, Qt::AscendingOrder);
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString csvPath = dir.filePath(QStringLiteral("results.csv"));
        const QString jsonPath = dir.filePath(QStringLiteral("results.json"));
        QCOMPARE(kw::exportResultsTable(*panel.shownModel(), csvPath), QString());
        QCOMPARE(kw::exportResultsTable(*panel.shownModel(), jsonPath), QString());

        // CSV: the header, then the rows as sorted: 0.1, 0.2, 0.3, refused (no number: last).
        const QList<QByteArray> lines = readAll(csvPath).trimmed().split('\n');
        QCOMPARE(lines.size(), 5);
        const int prediction = int(lines[0].split(',').indexOf("Prediction NRMSE"));
        QVERIFY(prediction >= 0);
        QCOMPARE(lines[1].split(',')[prediction], QByteArray("0.1"));
        QCOMPARE(lines[2].split(',')[prediction], QByteArray("0.2"));
        QCOMPARE(lines[3].split(',')[prediction], QByteArray("0.3"));
        QCOMPARE(lines[4].split(',')[prediction], QByteArray("refused"));

        // JSON: the same order; numbers are JSON numbers, a missing one null.
        const nlohmann::json doc = nlohmann::json::parse(readAll(jsonPath).toStdString());
        const nlohmann::json& rows = doc.at("results");
        QCOMPARE(rows.size(), std::size_t(4));
        const double expected[] = {0.1, 0.2, 0.3};
        for (std::size_t i = 0; i < 3; ++i) {
            const nlohmann::json& row = rows[i];
            QVERIFY2(row.at("Prediction NRMSE").is_number(), row.dump().c_str());
            QCOMPARE(row["Prediction NRMSE"].get<double>(), expected[i]);
            QCOMPARE(row["Modeling NRMSE"].get<double>(), expected[i] / 2);
            QVERIFY(row.at("ρ").is_number());
            QCOMPARE(row["ρ"].get<double>(), double(i + 1));
            QVERIFY(row.at("d").is_number());
            QVERIFY(row.at("Time (s)").is_number());
            QVERIFY(row.at("Best").is_boolean());
            QVERIFY(row.at("Improvement over SSM").is_null()); // no SSM in the table
            QCOMPARE(row.at("Status").get<std::string>(), std::string("ok"));
            QCOMPARE(row.at("Basis").get<std::string>(), std::string("monomial"));
        }
        QVERIFY(rows[3].at("Prediction NRMSE").is_null());
        QVERIFY(rows[3].at("Modeling NRMSE").is_null());
        QCOMPARE(rows[3].at("Status").get<std::string>(), std::string("refused"));
    }
};

QTEST_MAIN(ResultsTableTest)
#include "ResultsTableTest.moc"
