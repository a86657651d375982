#include "gui/panels/AnalysisPanel.h"

#include "report/AnalysisPlots.h"
#include "report/SweepTables.h"

#include <QHeaderView>
#include <QLabel>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include <cmath>

namespace kw {

namespace {

QString numberOrDash(const std::optional<double>& v, int precision = 4) {
    return v && std::isfinite(*v) ? QString::number(*v, 'g', precision) : QStringLiteral("–");
}

QString entryTitle(const koopman::FitOutcome& o) {
    QString what = QString::fromStdString(modelDisplayName(o.config.model));
    if (o.config.basis.empty())
        return what + QStringLiteral(" (d = %1)").arg(o.config.delays);
    return what + QStringLiteral(" (%1, \u03c1 = %2, d = %3)")
                      .arg(QString::fromStdString(o.config.basis))
                      .arg(o.config.degree())
                      .arg(o.config.delays);
}

} // namespace

AnalysisPanel::AnalysisPanel(QWidget* parent)
    : QWidget(parent), summary_(new QLabel(this)), tabs_(new QTabWidget(this)),
      poles_(new QCustomPlot(this)), modes_(new QTableWidget(this)), bode_(new QCustomPlot(this)),
      horizon_(new QCustomPlot(this)), residuals_(new QCustomPlot(this)), job_(this) {
    setObjectName(QStringLiteral("analysisPanel"));
    poles_->setObjectName(QStringLiteral("polePlot"));
    modes_->setObjectName(QStringLiteral("modeTable"));
    bode_->setObjectName(QStringLiteral("bodePlot"));
    horizon_->setObjectName(QStringLiteral("horizonPlot"));
    residuals_->setObjectName(QStringLiteral("residualPlot"));
    summary_->setWordWrap(true);
    summary_->setText(tr("Select a fitted model in the Results table to analyse it."));
    modes_->setColumnCount(7);
    modes_->setHorizontalHeaderLabels(
        {tr("re"), tr("im"), tr("|λ|"), tr("f_n"), tr("f"), tr("damping"), tr("τ")});
    modes_->verticalHeader()->setDefaultSectionSize(20);
    modes_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    modes_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    auto* poleSplit = new QSplitter(Qt::Horizontal, this);
    poleSplit->addWidget(poles_);
    poleSplit->addWidget(modes_);
    poleSplit->setStretchFactor(0, 3);
    poleSplit->setStretchFactor(1, 2);
    tabs_->addTab(poleSplit, tr("Poles"));
    tabs_->addTab(bode_, tr("Bode"));
    tabs_->addTab(horizon_, tr("Error vs horizon"));
    tabs_->addTab(residuals_, tr("Residuals"));
    for (QCustomPlot* p : plots()) {
        p->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
        p->setMinimumSize(280, 200);
    }
    keepPolePlotSquare(poles_);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    layout->addWidget(summary_);
    layout->addWidget(tabs_, 1);
}

QList<QCustomPlot*> AnalysisPanel::plots() const {
    return {poles_, bode_, horizon_, residuals_};
}

QCustomPlot* AnalysisPanel::currentPlot() const {
    return plots().value(tabs_->currentIndex(), poles_);
}

void AnalysisPanel::showEntry(const ResultEntry& entry,
                              std::shared_ptr<const koopman::Session> session) {
    if (!entry.outcome || !entry.outcome->model) {
        job_.cancel();
        outcome_.reset();
        dirty_ = false;
        clear(entry.outcome
                  ? tr("Nothing to analyse: this fit kept no model (%1).")
                        .arg(QString::fromLatin1(koopman::toString(entry.outcome->status)))
                  : QString());
        return;
    }
    outcome_ = entry.outcome;
    session_ = std::move(session);
    title_ = entryTitle(*outcome_);
    dirty_ = true;
    if (isVisible())
        start();
}

void AnalysisPanel::reset() {
    job_.cancel();
    outcome_.reset();
    session_.reset();
    dirty_ = false;
    clear(QString());
}

void AnalysisPanel::showEvent(QShowEvent* event) {
    QWidget::showEvent(event);
    if (dirty_)
        start();
}

void AnalysisPanel::start() {
    if (!outcome_ || !session_)
        return;
    dirty_ = false;
    summary_->setText(tr("Analysing %1…").arg(title_));
    // Eigenvalues of a lifted A and 50 h-step scores are numerical work: off the GUI thread.
    job_.start(
        [this, outcome = outcome_,
         session = session_](const JobContext& context) -> JobSlot::Delivery {
            koopman::AnalysisSubject subject;
            subject.model = outcome->model.get();
            subject.scaling = &outcome->scaling;
            subject.inputs = session->inputs;
            subject.outputs = session->outputs;
            subject.samplePeriod = koopman::sessionSamplePeriod(*session);
            subject.samplePeriodSource = "session";
            subject.session = session.get();
            auto result = std::make_shared<koopman::ModelAnalysis>(
                koopman::analyzeModel(subject, {}, context.cancel));
            return [this, result]() {
                current_ = std::move(*result);
                draw();
                ++shown_;
                emit analysisShown();
            };
        },
        [this](quint64, const QString& error) {
            clear(tr("Analysis failed: %1").arg(error));
            emit errorOccurred(error);
        });
}

void AnalysisPanel::clear(const QString& message) {
    current_.reset();
    for (QCustomPlot* p : plots()) {
        p->clearPlottables();
        p->clearItems();
        p->replot();
    }
    modes_->setRowCount(0);
    summary_->setText(message);
}

void AnalysisPanel::draw() {
    const koopman::ModelAnalysis& a = *current_;
    QString text = QStringLiteral("<b>%1</b> — ").arg(title_.toHtmlEscaped());
    if (a.hasStateMatrix)
        text += tr("%1, order %2; spectral radius %3, %4 mode(s) outside the unit circle")
                    .arg(QString::fromStdString(a.stateMatrixSource))
                    .arg(a.order)
                    .arg(a.spectralRadius, 0, 'g', 6)
                    .arg(a.modesOutside);
    else
        text += tr("no state matrix");
    text += a.hasSamplePeriod ? tr("; Ts = %1 s").arg(a.samplePeriod)
                              : tr("; no sample time: per-sample units");
    if (!a.note.empty())
        text += QStringLiteral("<br><i>%1</i>").arg(QString::fromStdString(a.note).toHtmlEscaped());
    if (a.residuals)
        text += tr("<br>Residuals on the %1 parts: %2 samples, 99 % band ±%3")
                    .arg(QString::fromStdString(a.partsRole))
                    .arg(a.residuals->samples)
                    .arg(a.residuals->band, 0, 'g', 3);
    summary_->setText(text);

    fillPolePlot(poles_, a, tr("Eigenvalues of the state matrix"));
    fillBodePlot(bode_, a, tr("Frequency response (output unit per input unit)"));
    fillHorizonPlot(horizon_, a, tr("Error versus horizon"));
    fillResidualPlot(residuals_, a, tr("Residual correlations of the one-step predictions"));
    for (QCustomPlot* p : plots())
        p->replot();

    const QString f = QString::fromStdString(a.frequencyUnit()),
                  t = QString::fromStdString(a.timeUnit());
    modes_->setHorizontalHeaderLabels({tr("re"), tr("im"), tr("|λ|"), tr("f_n (%1)").arg(f),
                                       tr("f (%1)").arg(f), tr("damping"), tr("τ (%1)").arg(t)});
    modes_->setRowCount(int(a.modes.size()));
    for (int r = 0; r < int(a.modes.size()); ++r) {
        const koopman::Mode& m = a.modes[std::size_t(r)];
        const QStringList cells{QString::number(m.lambda.real(), 'g', 5),
                                QString::number(m.lambda.imag(), 'g', 5),
                                QString::number(m.magnitude, 'g', 5),
                                numberOrDash(m.naturalFrequency),
                                numberOrDash(m.frequency),
                                numberOrDash(m.dampingRatio),
                                numberOrDash(m.timeConstant)};
        for (int c = 0; c < cells.size(); ++c) {
            auto* item = new QTableWidgetItem(cells[c]);
            if (m.magnitude > 1.0 + 1e-9)
                item->setForeground(QColor(200, 0, 0));
            modes_->setItem(r, c, item);
        }
    }
}

} // namespace kw
