#include "gui/panels/TraceView.h"

#include "gui/panels/ElidedLabel.h"
#include "report/FigureSupport.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace kw {

namespace {

QString roleHeading(koopman::PartRole role) {
    return role == koopman::PartRole::Train ? QObject::tr("Modeling (training parts)")
                                            : QObject::tr("Prediction (test parts)");
}

// "Modeling (training parts)" over "NRMSE 0.0123" (or the reason there is no number): two
// lines, as one was cut at both ends in a half-width column of a laptop screen.
QString scoredHeading(const koopman::SweepCell& cell, koopman::PartRole role) {
    const koopman::PartSetScore& score =
        role == koopman::PartRole::Train ? cell.outcome.train : cell.outcome.test;
    if (score.status == koopman::FitStatus::Ok && score.nrmse)
        return QObject::tr("%1\nNRMSE %2").arg(roleHeading(role)).arg(*score.nrmse, 0, 'g', 4);
    return QObject::tr("%1\n%2").arg(roleHeading(role),
                                     QString::fromLatin1(koopman::toString(score.status)));
}

} // namespace

TraceView::TraceView(QWidget* parent)
    : QWidget(parent), layout_(new QComboBox(this)),
      residual_(new QCheckBox(tr("Resi&dual (measured − model)"), this)),
      plot_(new QCustomPlot(this)), footer_(new ElidedLabel(2, this)), job_(this) {
    plot_->setObjectName(QStringLiteral("tracePlot"));
    layout_->setObjectName(QStringLiteral("traceLayoutCombo"));
    residual_->setObjectName(QStringLiteral("residualCheck"));
    footer_->setObjectName(QStringLiteral("cursorReadout"));
    layout_->addItem(tr("Modeling | prediction, side by side"), int(Layout::SideBySide));
    layout_->addItem(tr("Prediction (test parts)"), int(Layout::Prediction));
    layout_->addItem(tr("Modeling (training parts)"), int(Layout::Modeling));
    footer_->setFullText(
        tr("Move the mouse over the traces for a read-out; drag to pan, wheel to zoom, "
           "click a legend entry to hide its line. Select two or more rows to compare them."));
    auto* controls = new QHBoxLayout;
    auto* label = new QLabel(tr("Sho&w"), this);
    label->setBuddy(layout_);
    controls->addWidget(label);
    controls->addWidget(layout_);
    controls->addWidget(residual_);
    controls->addStretch(1);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(controls);
    layout->addWidget(plot_, 1);
    layout->addWidget(footer_);
    connect(residual_, &QCheckBox::toggled, this, [this](bool) { draw(); });
    connect(layout_, &QComboBox::currentIndexChanged, this, [this](int) { start(); });
    connect(plot_, &QCustomPlot::mouseMove, this, [this](QMouseEvent* event) {
        QCPAxisRect* rect = plot_->axisRectAt(event->pos());
        for (const TracePanelRef& p : panels_)
            if (p.rect == rect) {
                const double t = rect->axis(QCPAxis::atBottom)->pixelToCoord(event->pos().x());
                footer_->setFullText(readoutAt(t, p.output, columnRole(p.column)));
            }
    });
}

void TraceView::setLayoutMode(Layout layout) {
    layout_->setCurrentIndex(layout_->findData(int(layout)));
}

TraceView::Layout TraceView::layoutMode() const {
    return Layout(layout_->currentData().toInt());
}

void TraceView::setTraceRole(koopman::PartRole role) {
    setLayoutMode(role == koopman::PartRole::Train ? Layout::Modeling : Layout::Prediction);
}

koopman::PartRole TraceView::traceRole() const {
    return layoutMode() == Layout::Modeling ? koopman::PartRole::Train : koopman::PartRole::Test;
}

void TraceView::setResidual(bool residual) {
    residual_->setChecked(residual);
}

bool TraceView::residual() const {
    return residual_->isChecked();
}

koopman::PartRole TraceView::columnRole(int column) const {
    // The figure's columns are the computed roles in this order: modeling, prediction.
    const bool modeling = computed_ && computed_->modeling;
    return column == 0 && modeling ? koopman::PartRole::Train : koopman::PartRole::Test;
}

QString TraceView::footerText() const {
    return footer_->text();
}

const TraceSet* TraceView::traces(koopman::PartRole role, int cell) const {
    if (!computed_)
        return nullptr;
    const auto& sets =
        role == koopman::PartRole::Train ? computed_->modeling : computed_->prediction;
    return sets && cell >= 0 && cell < int(sets->size()) ? &(*sets)[std::size_t(cell)] : nullptr;
}

void TraceView::showCells(CellList cells, std::shared_ptr<const koopman::Session> session,
                          const QString& note) {
    cells_ = std::move(cells);
    session_ = std::move(session);
    note_ = note;
    start();
}

void TraceView::showNothing(const QString& title, const QString& message) {
    job_.cancel();
    cells_.clear();
    computed_.reset();
    panels_.clear();
    // A fresh, empty figure: the previous fit's title and axes must not stay over it.
    resetPlot(plot_, title, 0);
    plot_->replot();
    footer_->setFullText(message);
}

void TraceView::clear() {
    showNothing(QString(), QString());
    session_.reset();
}

void TraceView::start() {
    if (cells_.empty() || !session_)
        return;
    const Layout layout = layoutMode();
    const bool modeling = layout != Layout::Prediction;
    const bool prediction = layout != Layout::Modeling;
    // The free runs are numerical work: simulate off the GUI thread, draw when they come
    // back (the slot drops them if a newer selection or layout was chosen meanwhile).
    job_.start(
        [this, cells = cells_, session = session_, modeling,
         prediction](const JobContext& context) -> JobSlot::Delivery {
            auto computed = std::make_shared<Computed>();
            QStringList errors;
            const auto run = [&](koopman::PartRole role,
                                 std::optional<std::vector<TraceSet>>& out) {
                std::vector<TraceSet> sets;
                for (const auto& cell : cells) {
                    if (context.cancelled())
                        return;
                    sets.push_back(computeTraces(*cell, *session, role));
                }
                out = std::move(sets);
            };
            // A role without parts (a session with no training or no test run) leaves its
            // column out; the other still shows.
            for (const auto& [wanted, role, out] :
                 {std::tuple{modeling, koopman::PartRole::Train, &computed->modeling},
                  std::tuple{prediction, koopman::PartRole::Test, &computed->prediction}}) {
                if (!wanted)
                    continue;
                try {
                    run(role, *out);
                } catch (const std::exception& e) {
                    errors << QString::fromStdString(e.what());
                }
            }
            if (!computed->modeling && !computed->prediction)
                throw std::runtime_error(errors.join(QStringLiteral("; ")).toStdString());
            const QString error = errors.join(QStringLiteral("; "));
            return [this, computed, error]() {
                computed_ = std::move(*computed);
                footer_->setFullText(error.isEmpty() ? note_ : error);
                draw();
                ++shown_;
                emit tracesShown();
            };
        },
        [this](quint64, const QString& error) {
            computed_.reset();
            panels_.clear();
            resetPlot(plot_, QString(), 0);
            plot_->replot();
            footer_->setFullText(error);
            emit errorOccurred(error);
        });
}

TraceFigure TraceView::figure() const {
    TraceFigure f;
    if (!computed_ || cells_.empty())
        return f;
    for (const auto& cell : cells_)
        f.cellNames << cellDisplayName(*cell);
    const bool single = cells_.size() == 1;
    const bool sideBySide = computed_->modeling && computed_->prediction;
    const auto column = [&](koopman::PartRole role, const std::vector<TraceSet>& sets) {
        TraceColumn c;
        if (sideBySide)
            c.heading = single ? scoredHeading(*cells_.front(), role) : roleHeading(role);
        for (const TraceSet& s : sets)
            c.cells.push_back(residual() ? residualOf(s) : s);
        return c;
    };
    if (computed_->modeling)
        f.columns.push_back(column(koopman::PartRole::Train, *computed_->modeling));
    if (computed_->prediction)
        f.columns.push_back(column(koopman::PartRole::Test, *computed_->prediction));
    const QString suffix = residual() ? tr(" — residual") : QString();
    if (single)
        f.title = sideBySide ? cellDisplayName(*cells_.front()) + suffix
                             : f.columns.front().cells.front().title;
    else if (sideBySide)
        f.title = tr("%1 cells compared").arg(cells_.size()) + suffix;
    else
        f.title = tr("%1 cells compared on the %2")
                      .arg(cells_.size())
                      .arg(computed_->modeling ? tr("training parts") : tr("test parts")) +
                  suffix;
    return f;
}

void TraceView::draw() {
    if (!computed_)
        return;
    panels_ = fillTraceFigure(plot_, figure());
    plot_->replot();
}

QString TraceView::readoutAt(double t, int output, koopman::PartRole role) const {
    const TraceSet* first = traces(role);
    if (!first || first->time.isEmpty() || output < 0 || output >= int(first->measured.size()))
        return {};
    // Nearest sample on the (sorted) time axis.
    const QVector<double>& time = first->time;
    auto it = std::lower_bound(time.begin(), time.end(), t);
    if (it == time.end() || (it != time.begin() && t - *(it - 1) < *it - t))
        --it;
    const int k = int(it - time.begin());
    auto number = [](double v) {
        return std::isfinite(v) ? QString::number(v, 'g', 5) : QStringLiteral("—");
    };
    const QString channel =
        output < int(first->axisLabels.size()) ? first->axisLabels[std::size_t(output)] : QString();
    QStringList models;
    for (int c = 0; c < cellCount(); ++c)
        if (const TraceSet* s = traces(role, c))
            models << QStringLiteral("%1 %2").arg(
                cells_.size() == 1 ? s->modelName : cellDisplayName(*cells_[std::size_t(c)]),
                number(s->predicted[std::size_t(output)][k]));
    return tr("t = %1 s   %2: measured %3, %4")
        .arg(time[k], 0, 'f', 3)
        .arg(channel, number(first->measured[std::size_t(output)][k]),
             models.join(QStringLiteral(", ")));
}

} // namespace kw
