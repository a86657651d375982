#include "gui/ReproducePaperJob.h"

#include "koopman/data/SessionIo.h"
#include "koopman/evaluation/Sweep.h"
#include "koopman/rigs/RigSession.h"
#include "registry/HostMachineRate.h"
#include "registry/PluginRegistry.h"
#include "report/ReportWriter.h"

#include <QDir>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>

namespace kw {

namespace {

namespace fs = std::filesystem;

/// One sweep of the study and the report subfolder it writes.
struct Study {
    std::string name;  ///< report subfolder
    std::string rig;   ///< the session it sweeps
    std::string title; ///< its line in index.md
    koopman::SweepRequest request;
    std::shared_ptr<const koopman::Session> session;
    koopman::SweepResult result;
};

koopman::SweepRequest sweepOf(std::vector<std::string> bases, std::vector<std::string> models,
                              int from, int to, const koopman::MachineRate& rate) {
    koopman::SweepRequest r; // the shared parameters at their defaults, as the script's CLI sweeps
    r.bases = std::move(bases);
    r.models = std::move(models);
    r.degreeFrom = from;
    r.degreeTo = to;
    r.ssmBaseline = true;
    r.rate = rate;
    return r;
}

std::vector<Study> studiesOf(const ReproducePaperRequest& q, const koopman::MachineRate& rate) {
    std::vector<Study> s;
    s.push_back({"soft2d",
                 "soft2d",
                 "soft2d: one chamber, bending angle (Tables 2-4, Figs. 2-3)",
                 sweepOf(q.bases, q.models, 1, q.degrees2d, rate),
                 nullptr,
                 {}});
    s.push_back({"soft3d",
                 "soft3d",
                 "soft3d: three chambers, tip X-Y (Tables 5-7, Figs. 4-6)",
                 sweepOf(q.bases, q.models, 1, q.degrees3d, rate),
                 nullptr,
                 {}});
    if (q.degreeTable)
        s.push_back({"soft2d-degree",
                     "soft2d",
                     "soft2d over the degree (Table 8)",
                     sweepOf({"monomial", "hermite"}, {"linear", "nonlinear"}, 2, 5, rate),
                     nullptr,
                     {}});
    return s;
}

/// The arm's session in `folder`: read when a session is there, else simulated and saved.
std::shared_ptr<const koopman::Session> armSession(const std::string& rig, const fs::path& folder,
                                                   long long samples) {
    if (fs::exists(folder / "session.json"))
        return std::make_shared<const koopman::Session>(koopman::loadSessionFolder(folder));
    koopman::SimulationPlan plan = koopman::defaultSimulationPlan(rig);
    if (samples > 0) {
        plan.samples = koopman::Index(samples);
        plan.split = koopman::defaultSplit(rig, plan.samples);
    }
    auto session = std::make_shared<const koopman::Session>(koopman::simulateSession(plan));
    fs::create_directories(folder);
    koopman::saveSession(*session, folder);
    return session;
}

} // namespace

ReproducePaperRequest ReproducePaperRequest::paper(const QString& folder) {
    ReproducePaperRequest r;
    r.folder = folder;
    if (qEnvironmentVariableIntValue("KW_REPRODUCE_SMALL") == 1) {
        r.bases = {"monomial"};
        r.models = {"linear"};
        r.degrees2d = r.degrees3d = 1;
        r.degreeTable = false;
        r.samples = 600;
    }
    return r;
}

ReproducePaperJob::ReproducePaperJob(const PluginRegistry& registry, QObject* parent)
    : QObject(parent), registry_(registry), slot_(this) {}

void ReproducePaperJob::cancel() {
    if (slot_.cancel())
        emit cancelled();
}

void ReproducePaperJob::start(ReproducePaperRequest request) {
    const koopman::PluginLookup lookup = registry_.lookup();
    const fs::path folder = QDir(request.folder).absolutePath().toStdString();
    slot_.start(
        [this, request, lookup, folder](const JobContext& job) -> JobSlot::Delivery {
            // The host's rate, as every GUI sweep has it (cached; measured once otherwise).
            auto studies =
                std::make_shared<std::vector<Study>>(studiesOf(request, hostMachineRate()));
            // Two simulations and the sweeps: each simulation counts as one sweep's share.
            const double steps = double(studies->size()) + 2.0;
            const auto report = [this, &job](const QString& text, double fraction) {
                job.post([this, text, fraction] { emit progress(text, fraction); });
            };
            std::map<std::string, std::shared_ptr<const koopman::Session>> sessions;
            int step = 0;
            for (const char* rig : {"soft2d", "soft3d"}) {
                report(tr("%1: simulating the virtual arm").arg(QLatin1String(rig)), step / steps);
                sessions[rig] = armSession(rig, folder / rig, request.samples);
                ++step;
                if (job.cancelled())
                    return [] {}; // cancel() said so already; the slot drops this anyway
            }
            for (Study& s : *studies) {
                s.session = sessions[s.rig];
                const QString name = QString::fromStdString(s.name);
                const int done = step;
                s.result = koopman::runSweepWithStatus(
                    *s.session, s.request, lookup,
                    [&](const koopman::SweepStatus& status) {
                        report(tr("%1: sweep, %2 of %3 cells")
                                   .arg(name)
                                   .arg(status.done)
                                   .arg(status.total),
                               (done + status.fraction()) / steps);
                    },
                    job.cancel);
                if (s.result.cancelled)
                    return [] {};
                ++step;
            }
            return [this, studies, folder] {
                // The figures are widgets: the reports are written here, on the GUI thread.
                try {
                    const fs::path reportFolder = folder / "report";
                    fs::create_directories(reportFolder);
                    std::string index =
                        "# Koopman Workbench: the paper's study on the virtual soft robots\n\n";
                    for (const Study& s : *studies) {
                        ReportOptions options;
                        options.folder = reportFolder / s.name;
                        options.commandLine = "koopman-workbench: Run > Reproduce the paper";
                        (void)writeReport(s.result, *s.session, options);
                        index += "- [" + s.title + "](" + s.name + "/tables.md)\n";
                    }
                    const fs::path indexFile = reportFolder / "index.md";
                    std::ofstream(indexFile) << index;
                    if (!fs::exists(indexFile))
                        throw std::runtime_error("cannot write " + indexFile.string());
                    emit finished(QString::fromStdString(indexFile.string()));
                } catch (const std::exception& e) {
                    emit failed(QString::fromStdString(e.what()));
                }
            };
        },
        [this](quint64, const QString& message) { emit failed(message); });
}

} // namespace kw
