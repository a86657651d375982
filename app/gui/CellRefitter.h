#pragma once
#include "jobs/JobSlot.h"
#include "koopman/data/Session.h"
#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/Sweep.h"

#include <QObject>
#include <QString>

#include <memory>
#include <vector>

namespace kw {

/// @brief Fits again, off the GUI thread, the sweep cells whose models the sweep did not keep
/// (it keeps the best cells' and the baselines' only, so that a large grid never holds every
/// fitted model at once), so that any cell can be drawn and compared.
///
/// A cell is refit with its own recorded config (`outcome.config`) through runFit, the path
/// of the Fit button, on its own JobSlot (a user's fit or sweep is never cancelled by it);
/// a new request supersedes the running one, whose results are then dropped.
class CellRefitter : public QObject {
    Q_OBJECT
public:
    /// One cell to refit: the sweep that holds it and the session it ran on.
    struct Request {
        std::shared_ptr<const koopman::SweepResult> sweep;
        const koopman::SweepCell* cell = nullptr;
        std::shared_ptr<const koopman::Session> session;
    };
    /// What came back: the cell's outcome as the sweep scored it, with the refit model.
    struct Refit {
        std::shared_ptr<const koopman::SweepResult> sweep;
        const koopman::SweepCell* cell = nullptr;
        std::shared_ptr<const koopman::FitOutcome> outcome;
    };

    explicit CellRefitter(koopman::PluginLookup lookup, QObject* parent = nullptr);

    /// True for a sweep cell that ran to a model the sweep then dropped.
    [[nodiscard]] static bool needsRefit(const koopman::SweepCell& cell,
                                         const koopman::FitOutcome& shown);
    /// Refits `requests` one after another; cancels (and drops) a refit still running.
    void refit(std::vector<Request> requests);
    /// Drops the running refit, if any.
    void cancel() { slot_.cancel(); }
    [[nodiscard]] bool isBusy() const { return slot_.isBusy(); }
    /// Blocks until every refit started so far has returned (tests: a superseded one too).
    void waitForDone() { slot_.waitForDone(); }
    /// The cell's fit request: its recorded config, the sweep's memory limit, no time limit
    /// (the user asked for this cell) and no validation fit (its scores are the sweep's).
    [[nodiscard]] static koopman::FitRequest requestOf(const koopman::SweepCell& cell,
                                                       const koopman::SweepRequest& sweep);

signals:
    /// The cell named `label` (1-based `index` of `count`) is being refit now.
    void refitting(const QString& label, int index, int count);
    /// Every requested cell, refit; emitted only for the newest request.
    void refitted(const std::vector<kw::CellRefitter::Refit>& refits);
    void failed(const QString& message);

private:
    koopman::PluginLookup lookup_;
    JobSlot slot_;
};

} // namespace kw
