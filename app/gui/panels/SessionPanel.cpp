#include "gui/panels/SessionPanel.h"

#include "gui/dialogs/CsvImportDialog.h"
#include "koopman/Error.h"
#include "koopman/data/SessionIo.h"
#include "gui/plots/PlotStyle.h"
#include "report/FigureSupport.h"

#include <QColor>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSettings>
#include <QStyle>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include <algorithm>

namespace kw {

namespace {

QString roleText(const koopman::Run& run) {
    switch (run.role) {
    case koopman::RunRole::Train: return QStringLiteral("train");
    case koopman::RunRole::Test: return QStringLiteral("test");
    case koopman::RunRole::Split: return QStringLiteral("split");
    }
    return {};
}

QString channelText(const koopman::ChannelList& list) {
    QStringList names;
    for (const auto& c : list)
        names << QString::fromStdString(c.name) +
                     (c.unit.empty() ? QString() : QStringLiteral(" [%1]").arg(QString::fromStdString(c.unit)));
    return names.join(QStringLiteral(", "));
}

} // namespace

SessionPanel::SessionPanel(QWidget* parent)
    : QWidget(parent), summary_(new QLabel(tr("No session open."), this)),
      runs_(new QTableWidget(0, 6, this)), role_(new QComboBox(this)), split_(new QSpinBox(this)),
      plot_(new QCustomPlot(this)) {
    summary_->setWordWrap(true);
    summary_->setObjectName(QStringLiteral("sessionSummary"));
    runs_->setObjectName(QStringLiteral("runsTable"));
    runs_->setHorizontalHeaderLabels(
        {tr("Run"), tr("Role"), tr("Samples"), tr("Split"), tr("Gaps"), tr("Status")});
    // The Status column takes the width left (and shrinks to its header, not to a
    // default 100 px as a stretched last section would).
    runs_->horizontalHeader()->setSectionResizeMode(5, QHeaderView::Stretch);
    runs_->verticalHeader()->hide(); // the Run column names each row
    runs_->setSelectionBehavior(QAbstractItemView::SelectRows);
    runs_->setSelectionMode(QAbstractItemView::SingleSelection);
    runs_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    role_->addItems({QStringLiteral("train"), QStringLiteral("test"), QStringLiteral("split")});
    role_->setObjectName(QStringLiteral("roleCombo"));
    split_->setObjectName(QStringLiteral("splitSpin"));
    split_->setRange(1, 1);
    // Readable: a title, the legend and two axes need this much (the dock scrolls on a short
    // screen); under Xvfb at 200 px the tick labels of the two panels overlapped.
    plot_->setMinimumHeight(kRawPlotMinimumHeight);

    auto* openFolder = new QPushButton(tr("Session…"), this);
    auto* openCsv = new QPushButton(tr("CSV…"), this);
    auto* openMat = new QPushButton(tr(".mat…"), this);
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(openFolder);
    buttons->addWidget(openCsv);
    buttons->addWidget(openMat);
    auto* edit = new QFormLayout;
    edit->addRow(tr("Role"), role_);
    edit->addRow(tr("Split at"), split_);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(buttons);
    layout->addWidget(summary_);
    layout->addWidget(runs_);
    layout->addLayout(edit);
    layout->addWidget(plot_, 1);

    fitColumns();
    connect(openFolder, &QPushButton::clicked, this, &SessionPanel::chooseFolder);
    connect(openCsv, &QPushButton::clicked, this, &SessionPanel::chooseCsv);
    connect(openMat, &QPushButton::clicked, this, &SessionPanel::chooseMat);
    connect(runs_, &QTableWidget::currentCellChanged, this,
            [this](int row, int, int, int) { showRun(row); });
    connect(role_, &QComboBox::activated, this, [this](int) { applyRoleEdit(); });
    connect(split_, &QSpinBox::editingFinished, this, &SessionPanel::applyRoleEdit);
}

bool SessionPanel::openPath(const QString& path, const koopman::CsvColumns& csv) {
    koopman::CsvColumns columns = csv;
    if (path.endsWith(QStringLiteral(".csv"), Qt::CaseInsensitive) && columns.inputs.empty()) {
        CsvImportDialog dialog(path, this);
        if (!dialog.isValid()) {
            emit errorOccurred(dialog.errorText());
            return false;
        }
        if (dialog.exec() != QDialog::Accepted)
            return false;
        columns = dialog.columns();
    }
    try {
        setSession(koopman::loadSession(path.toStdString(), columns), path);
        csv_ = columns;
        return true;
    } catch (const std::exception& e) {
        emit errorOccurred(QString::fromStdString(e.what()));
        return false;
    }
}

void SessionPanel::setSession(koopman::Session session, const QString& source) {
    session_ = std::make_shared<const koopman::Session>(std::move(session));
    source_ = source;
    csv_ = {};
    for (const std::string& w : session_->warnings)
        emit warningIssued(QString::fromStdString(w));
    refreshTable();
    emit sessionOpened();
    emit sessionChanged();
}

// A preference kept with QSettings: the file dialogs start where the last session came from.
QString SessionPanel::lastDirectory() const {
    return QSettings().value(QStringLiteral("dialogs/lastDirectory")).toString();
}

void SessionPanel::rememberDirectory(const QString& dir) {
    QSettings().setValue(QStringLiteral("dialogs/lastDirectory"), dir);
}

void SessionPanel::chooseFolder() {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Open a session folder"), lastDirectory());
    if (!dir.isEmpty() && openPath(dir))
        rememberDirectory(QFileInfo(dir).absolutePath());
}

void SessionPanel::chooseCsv() {
    const QString file = QFileDialog::getOpenFileName(this, tr("Import a CSV file"), lastDirectory(),
                                                      tr("CSV files (*.csv)"));
    if (!file.isEmpty() && openPath(file))
        rememberDirectory(QFileInfo(file).absolutePath());
}

void SessionPanel::chooseMat() {
    const QString file = QFileDialog::getOpenFileName(this, tr("Import a MATLAB file"), lastDirectory(),
                                                      tr("MATLAB files (*.mat)"));
    if (!file.isEmpty() && openPath(file))
        rememberDirectory(QFileInfo(file).absolutePath());
}

void SessionPanel::refreshTable() {
    const koopman::Session& s = *session_;
    // Non-breaking spaces keep "Ts = 0.1 s" on one line in a narrow dock.
    const QString runs =
        s.runs.size() == 1 ? tr("1 run") : tr("%1 runs").arg(s.runs.size());
    summary_->setText(tr("<b>%1</b> — %2, Ts&nbsp;=&nbsp;%3&nbsp;s<br>inputs: %4<br>outputs: %5")
                          .arg(QString::fromStdString(s.name), runs)
                          .arg(s.samplePeriod)
                          .arg(channelText(s.inputs), channelText(s.outputs)));
    runs_->setRowCount(int(s.runs.size()));
    for (int i = 0; i < int(s.runs.size()); ++i) {
        const koopman::Run& r = s.runs[std::size_t(i)];
        const QStringList cells{QString::fromStdString(r.name), roleText(r),
                                QString::number(r.samples()),
                                r.role == koopman::RunRole::Split ? QString::number(r.split) : QString(),
                                QString::number(r.gaps.size()),
                                // An unusable run (koopman::Run::problem) says why, in the
                                // words the CLI prints.
                                r.usable() ? tr("ok")
                                           : tr("unusable: %1").arg(QString::fromStdString(r.problem))};
        for (int c = 0; c < cells.size(); ++c) {
            auto* item = new QTableWidgetItem(cells[c]);
            if (!r.usable()) {
                item->setForeground(QColor(Qt::darkRed));
                item->setToolTip(QString::fromStdString(r.problem));
            }
            if (c == 0)
                item->setToolTip(item->text()); // a long run name is cut in the column
            runs_->setItem(i, c, item);
        }
    }
    fitColumns();
    // The editor and the raw plot always show a run of this session: setCurrentCell emits
    // nothing when the old session's current cell was (0, 0) already, so show it here, or
    // the old run's length would stay behind in the split box (issue 13).
    {
        const QSignalBlocker block(runs_);
        if (!s.runs.empty())
            runs_->setCurrentCell(0, 0);
    }
    showRun(s.runs.empty() ? -1 : 0);
}

void SessionPanel::fitColumns() {
    // Every column at least as wide as its header and its numbers, run names up to a
    // modest width, and the table (so the dock) as wide as that: "Samples", not "Sa".
    QHeaderView* header = runs_->horizontalHeader();
    runs_->resizeColumnsToContents();
    const int runWidth = std::max(header->sectionSizeHint(0), fontMetrics().averageCharWidth() * 14);
    if (header->sectionSize(0) > runWidth)
        header->resizeSection(0, runWidth);
    const int last = runs_->columnCount() - 1;
    // Room for a vertical scroll bar too: a short dock shows a few rows and scrolls.
    int width = 2 * runs_->frameWidth() + header->sectionSizeHint(last) +
                style()->pixelMetric(QStyle::PM_ScrollBarExtent) + 2;
    for (int c = 0; c < last; ++c)
        width += header->sectionSize(c);
    runs_->setMinimumWidth(width);
    // As tall as its rows, up to five (more scroll): the raw plot gets the rest.
    const int rows = std::clamp(runs_->rowCount(), 2, 5);
    runs_->setFixedHeight(header->sizeHint().height() + rows * runs_->verticalHeader()->defaultSectionSize() +
                          2 * runs_->frameWidth() + style()->pixelMetric(QStyle::PM_ScrollBarExtent));
    emit minimumWidthChanged();
}

void SessionPanel::showRun(int row) {
    if (!session_ || row < 0 || row >= int(session_->runs.size())) {
        // No run: an empty editor and an empty plot, nothing of a session before.
        shownRun_ = -1;
        role_->setEnabled(false);
        split_->setEnabled(false);
        resetPlot(plot_, QString(), 2);
        plot_->legend->setVisible(false);
        plot_->replot();
        return;
    }
    shownRun_ = row;
    role_->setEnabled(true);
    const koopman::Run& run = session_->runs[std::size_t(row)];
    role_->setCurrentIndex(int(run.role));
    split_->setRange(1, std::max<int>(1, int(run.samples()) - 1));
    split_->setValue(run.role == koopman::RunRole::Split ? int(run.split) : int(run.samples() * 0.8));
    split_->setEnabled(run.role == koopman::RunRole::Split);

    // Raw data: inputs on the upper panel, outputs on the lower one, original units.
    const auto rects = resetPlot(plot_, QString::fromStdString(run.name), 2);
    // Three legend entries a row fit the dock (six a row were cut off at its edge); set
    // before the entries, as a grid wraps only what is added after.
    plot_->legend->setWrap(3);
    const QVector<double> t(run.t.data(), run.t.data() + run.t.size());
    auto addSeries = [&](QCPAxisRect* rect, const koopman::Matrix& m,
                         const koopman::ChannelList& channels, const QString& axis, int firstColour) {
        for (int c = 0; c < int(m.cols()); ++c) {
            auto* graph = plot_->addGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
            const koopman::Vector col = m.col(c);
            graph->setData(t, QVector<double>(col.data(), col.data() + col.size()), true);
            graph->setName(QString::fromStdString(channels[std::size_t(c)].name));
            graph->setPen(QPen(seriesColor(firstColour + c)));
        }
        rect->axis(QCPAxis::atLeft)->setLabel(axis);
        rect->axis(QCPAxis::atBottom)->rescale();
        rect->axis(QCPAxis::atLeft)->rescale();
        // A dock is narrow: few ticks, so "10000" and "12000" never run into each other.
        for (QCPAxis* a : {rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft)})
            a->ticker()->setTickCount(kRawPlotTicks);
    };
    // One legend for both panels: the outputs' colours follow the inputs', never repeat them.
    addSeries(rects[0], run.u, session_->inputs, tr("inputs"), 0);
    addSeries(rects[1], run.y, session_->outputs, tr("outputs"), int(run.u.cols()));
    // One time label, under the lower panel.
    rects[1]->axis(QCPAxis::atBottom)->setLabel(tr("time (s)"));
    plot_->replot();
}

void SessionPanel::applyRoleEdit() {
    const int row = runs_->currentRow();
    if (!session_ || row < 0 || row != shownRun_ || row >= int(session_->runs.size()))
        return;
    // Copy on write: jobs and plots may still hold the session as it was.
    auto edited = std::make_shared<koopman::Session>(*session_);
    koopman::Run& run = edited->runs[std::size_t(row)];
    run.role = koopman::RunRole(role_->currentIndex());
    if (run.role == koopman::RunRole::Split)
        run.split = std::size_t(split_->value());
    session_ = edited;
    split_->setEnabled(run.role == koopman::RunRole::Split);
    runs_->item(row, 1)->setText(roleText(run));
    runs_->item(row, 3)->setText(run.role == koopman::RunRole::Split ? QString::number(run.split) : QString());
    fitColumns();
    emit sessionChanged();
}

nlohmann::json SessionPanel::state() const {
    if (!session_)
        return {{"path", nullptr}, {"runs", nlohmann::json::array()}};
    nlohmann::json runs = nlohmann::json::array();
    for (const koopman::Run& r : session_->runs)
        runs.push_back({{"name", r.name},
                        {"role", roleText(r).toStdString()},
                        {"split", r.role == koopman::RunRole::Split ? nlohmann::json(r.split)
                                                                    : nlohmann::json(nullptr)}});
    nlohmann::json s{{"path", QFileInfo(source_).absoluteFilePath().toStdString()},
                     {"runs", std::move(runs)}};
    if (!csv_.inputs.empty() || !csv_.outputs.empty())
        s["csv_columns"] = {{"inputs", csv_.inputs}, {"outputs", csv_.outputs}};
    // The run shown in the editor and the raw plot, by name.
    const int shown = runs_->currentRow();
    if (shown >= 0 && shown < int(session_->runs.size()))
        s["shown_run"] = session_->runs[std::size_t(shown)].name;
    return s;
}

QString SessionPanel::setState(const nlohmann::json& s) {
    if (!s.is_object() || !s.contains("path"))
        return tr("session.path: missing");
    if (s["path"].is_null())
        return {};
    if (!s["path"].is_string())
        return tr("session.path: expected a path");
    const QString path = QString::fromStdString(s["path"].get<std::string>());
    koopman::CsvColumns columns;
    koopman::Session loaded;
    try {
        if (s.contains("csv_columns")) {
            columns.inputs = s["csv_columns"].at("inputs").get<std::vector<std::string>>();
            columns.outputs = s["csv_columns"].at("outputs").get<std::vector<std::string>>();
        }
        loaded = koopman::loadSession(path.toStdString(), columns);
    } catch (const nlohmann::json::exception& e) {
        return tr("session.csv_columns: %1").arg(QString::fromUtf8(e.what()));
    } catch (const std::exception& e) {
        return tr("session.path: cannot open %1: %2").arg(path, QString::fromStdString(e.what()));
    }
    const nlohmann::json runs = s.value("runs", nlohmann::json::array());
    if (!runs.is_array())
        return tr("session.runs: expected an array");
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const nlohmann::json& r = runs[i];
        const QString where = QStringLiteral("session.runs[%1]").arg(i);
        const std::string name = r.value("name", std::string());
        auto run = std::find_if(loaded.runs.begin(), loaded.runs.end(),
                                [&name](const koopman::Run& x) { return x.name == name; });
        if (run == loaded.runs.end())
            return tr("%1.name: %2 has no run '%3'").arg(where, path, QString::fromStdString(name));
        const std::string role = r.value("role", std::string());
        if (role == "train") {
            run->role = koopman::RunRole::Train;
        } else if (role == "test") {
            run->role = koopman::RunRole::Test;
        } else if (role == "split") {
            const nlohmann::json split = r.value("split", nlohmann::json());
            if (!split.is_number_unsigned() || split.get<std::size_t>() < 1 ||
                split.get<std::size_t>() >= std::size_t(run->samples()))
                return tr("%1.split: expected 1 … %2 for run '%3'")
                    .arg(where)
                    .arg(run->samples() - 1)
                    .arg(QString::fromStdString(name));
            run->role = koopman::RunRole::Split;
            run->split = split.get<std::size_t>();
        } else {
            return tr("%1.role: expected train, test or split").arg(where);
        }
    }
    setSession(std::move(loaded), path);
    csv_ = columns;
    if (s.contains("shown_run")) { // absent in older workspaces: the first run is shown
        if (!s["shown_run"].is_string())
            return tr("session.shown_run: expected a run name");
        const std::string shown = s["shown_run"].get<std::string>();
        for (std::size_t i = 0; i < session_->runs.size(); ++i)
            if (session_->runs[i].name == shown)
                runs_->setCurrentCell(int(i), 0);
    }
    return {};
}

} // namespace kw
