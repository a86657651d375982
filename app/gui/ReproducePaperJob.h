#pragma once
#include "jobs/JobSlot.h"

#include <QObject>
#include <QString>

#include <string>
#include <vector>

namespace kw {

class PluginRegistry;

/// @brief What "Reproduce the paper" runs: packaging/reproduce-paper.sh's main job, in the
/// workbench. The two built-in virtual arms are simulated into `folder`/soft2d and
/// `folder`/soft3d (kept when already there), each is swept over the bases × models ×
/// degrees with the SSM baseline, and the reports go to `folder`/report/<study>, with
/// `folder`/report/index.md linking them.
struct ReproducePaperRequest {
    QString folder;
    std::vector<std::string> bases{"monomial", "hermite", "gaussian", "fourier", "sparse-fourier"};
    std::vector<std::string> models{"linear", "bilinear", "nonlinear"};
    int degrees2d = 3;       ///< ρ = 1 … this on the one-chamber arm
    int degrees3d = 2;       ///< on the three-chamber arm (the Fourier basis grows as 5^p)
    bool degreeTable = true; ///< Table 8's sweep: monomial, Hermite × KLM, KNM, ρ = 2 … 5 on soft2d
    long long samples = 0; ///< samples per simulated arm; 0: the paper's length

    /// The paper's study into `folder`; with KW_REPRODUCE_SMALL=1 in the environment a small
    /// one (600 samples an arm, monomial × KLM, ρ = 1, no Table 8: seconds, not minutes) for
    /// tests and a quick look (docs/user-guide.md).
    [[nodiscard]] static ReproducePaperRequest paper(const QString& folder);
};

/// @brief Runs a ReproducePaperRequest on a JobSlot: the simulations and sweeps off the GUI
/// thread with progress and cancel; the reports (figures are widgets) on the GUI thread when
/// the sweeps are done.
class ReproducePaperJob : public QObject {
    Q_OBJECT
public:
    explicit ReproducePaperJob(const PluginRegistry& registry, QObject* parent = nullptr);

    void start(ReproducePaperRequest request);
    /// Stops the job; nothing is written after the sweep that was running.
    void cancel();
    [[nodiscard]] bool isBusy() const { return slot_.isBusy(); }

signals:
    /// "soft3d: sweep, 12 of 46 cells", the whole job's share done in [0, 1].
    void progress(const QString& text, double fraction);
    /// The report is written; `indexFile` is its index.md.
    void finished(const QString& indexFile);
    void failed(const QString& message);
    void cancelled();

private:
    const PluginRegistry& registry_;
    JobSlot slot_;
    bool cancelling_ = false;
};

} // namespace kw
