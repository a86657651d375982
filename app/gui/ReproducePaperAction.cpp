#include "gui/ReproducePaperAction.h"

#include "gui/DialogFolders.h"
#include "gui/ReproducePaperJob.h"
#include "gui/panels/LogPanel.h"

#include <QDesktopServices>
#include <QFileDialog>
#include <QFileInfo>
#include <QProgressBar>
#include <QPushButton>
#include <QUrl>

#include <cmath>

namespace kw {

ReproducePaperAction::ReproducePaperAction(const PluginRegistry& registry, Feedback feedback,
                                           QWidget* parent)
    : QObject(parent), parent_(parent), job_(new ReproducePaperJob(registry, this)),
      feedback_(std::move(feedback)) {
    connect(job_, &ReproducePaperJob::progress, this, [this](const QString& text, double fraction) {
        feedback_.progress->setValue(int(std::lround(feedback_.progressSteps * fraction)));
        feedback_.showStatus(tr("Reproducing the paper: %1").arg(text), false);
    });
    connect(job_, &ReproducePaperJob::finished, this, [this](const QString& index) {
        feedback_.cancel->setEnabled(false);
        feedback_.progress->setValue(feedback_.progressSteps);
        const QString done = tr("Paper reproduced: the report is in %1").arg(index);
        feedback_.showStatus(done, false);
        feedback_.log->info(done);
        if (openReport_)
            openReport_(index);
        else
            QDesktopServices::openUrl(QUrl::fromLocalFile(QFileInfo(index).absolutePath()));
        emit ended();
    });
    connect(job_, &ReproducePaperJob::failed, this, [this](const QString& message) {
        feedback_.cancel->setEnabled(false);
        showError(tr("Reproducing the paper failed: %1").arg(message));
        emit ended();
    });
    connect(job_, &ReproducePaperJob::cancelled, this, [this] {
        feedback_.cancel->setEnabled(false);
        const QString text = tr("Reproducing the paper cancelled; the report was not written");
        feedback_.showStatus(text, false);
        feedback_.log->info(text);
        emit ended();
    });
}

QString ReproducePaperAction::chooseFolder() {
    const QString folder = QFileDialog::getExistingDirectory(
        parent_, tr("Reproduce the paper into (the arms' sessions and the report)"),
        dialogFolders::startPath(dialogFolders::Kind::Export));
    if (!folder.isEmpty())
        dialogFolders::remember(dialogFolders::Kind::Export, folder, true);
    return folder;
}

void ReproducePaperAction::start(const QString& folder) {
    ReproducePaperRequest request = ReproducePaperRequest::paper(folder);
    feedback_.cancel->setEnabled(true);
    feedback_.progress->setRange(0, feedback_.progressSteps);
    feedback_.progress->setValue(0);
    const QString text = tr("Reproducing the paper into %1…").arg(folder);
    feedback_.showStatus(text, false);
    feedback_.log->info(text);
    job_->start(std::move(request));
}

void ReproducePaperAction::cancel() { job_->cancel(); }

bool ReproducePaperAction::isBusy() const { return job_->isBusy(); }

void ReproducePaperAction::showError(const QString& message) {
    feedback_.log->error(message);
    feedback_.showStatus(message, true);
}

} // namespace kw
