// koopman-cli predict: free run of a saved model on a session's runs (CONTRACT.md).
#include "cli/CliSupport.h"
#include "cli/Commands.h"
#include "cli/ScoreTable.h"

#include "koopman/Error.h"
#include "koopman/data/SessionIo.h"
#include "koopman/evaluation/SavedModel.h"
#include "koopman/evaluation/Score.h"

#include <QCommandLineParser>

#include <cstdio>
#include <sstream>

namespace kwcli {

namespace {

/// One evaluated part: where it comes from, its simulation, and its own score.
struct PredictedPart {
    koopman::Part part;   ///< in original units
    koopman::Part scaled;
    koopman::Trajectory trajectory;
    int indexInRun = 1;   ///< 1-based among the parts of its run and role
    koopman::PartSetScore score;
};

const char* roleName(koopman::PartRole role) {
    return role == koopman::PartRole::Train ? "train" : "test";
}

void addPredictOptions(QCommandLineParser& parser) {
    addModelCommandArguments(parser, QStringLiteral("predict"), QStringLiteral(
        "Free-runs a saved model on the parts of SESSION and prints the NRMSE of every run and "
        "part (METHOD.md §7)."));
    parser.addPositionalArgument(QStringLiteral("SESSION"),
                                 QStringLiteral("Session folder, session.json, .csv or .mat."));
    parser.addOption({QStringLiteral("run"), QStringLiteral("Only the parts of this run."),
                      QStringLiteral("NAME")});
    parser.addOption({QStringLiteral("out"),
                      QStringLiteral("Write measured and predicted outputs (original units) as CSV."),
                      QStringLiteral("TRACES.csv")});
    addJsonOption(parser);
    addCsvColumnOptions(parser);
    addPluginDirOption(parser);
}

std::vector<PredictedPart> predictParts(const koopman::SavedModel& saved,
                                        const koopman::Session& session, const QString& runName) {
    std::vector<PredictedPart> out;
    for (koopman::PartRole role : {koopman::PartRole::Train, koopman::PartRole::Test}) {
        for (koopman::Part& part : koopman::partsOf(session, role)) {
            if (!runName.isEmpty() && part.run != runName.toStdString())
                continue;
            PredictedPart p;
            p.scaled = saved.scaling.scalePart(part);
            p.trajectory = saved.model->simulate(p.scaled);
            for (const PredictedPart& before : out)
                if (before.part.run == part.run && before.part.role == role)
                    ++p.indexInRun;
            p.score = koopman::scoreTrajectories({p.scaled}, {p.trajectory},
                                                 saved.model->config().delays + 1);
            p.part = std::move(part);
            out.push_back(std::move(p));
        }
    }
    return out;
}

koopman::PartSetScore scoreRole(const koopman::SavedModel& saved,
                                const std::vector<PredictedPart>& parts, koopman::PartRole role) {
    std::vector<koopman::Part> scaled;
    std::vector<koopman::Trajectory> trajectories;
    for (const PredictedPart& p : parts)
        if (p.part.role == role) {
            scaled.push_back(p.scaled);
            trajectories.push_back(p.trajectory);
        }
    return koopman::scoreTrajectories(scaled, trajectories, saved.model->config().delays + 1);
}

std::string number(double v) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", v);
    return text;
}

/// t, run, part, role, then each output measured and predicted, in original units; the
/// predicted cell is empty where the model predicts nothing (before its first row, after a
/// divergence).
void writeTraces(const std::string& file, const koopman::SavedModel& saved,
                 const std::vector<PredictedPart>& parts) {
    std::ostringstream csv;
    csv << "t,run,part,role";
    for (const koopman::Channel& c : saved.outputs)
        csv << ',' << c.name << ',' << c.name << "_predicted";
    csv << '\n';
    for (const PredictedPart& p : parts) {
        const koopman::Matrix predicted = saved.scaling.unscaleOutputs(p.trajectory.y);
        const koopman::Index stop =
            p.trajectory.diverged && p.trajectory.divergedAt >= 0 ? p.trajectory.divergedAt
                                                                 : p.part.samples();
        for (koopman::Index k = 0; k < p.part.samples(); ++k) {
            csv << number(p.part.t(k)) << ',' << p.part.run << ',' << p.indexInRun << ','
                << roleName(p.part.role);
            const bool valid = k >= p.trajectory.first && k < stop;
            for (koopman::Index j = 0; j < p.part.y.cols(); ++j) {
                csv << ',' << number(p.part.y(k, j)) << ',';
                if (valid)
                    csv << number(predicted(k, j));
            }
            csv << '\n';
        }
    }
    koopman::writeFileAtomically(file, csv.str());
}

nlohmann::json partJson(const PredictedPart& p) {
    nlohmann::json j = koopman::toJson(p.score);
    j.erase("per_run");
    j["run"] = p.part.run;
    j["part"] = p.indexInRun;
    j["role"] = roleName(p.part.role);
    j["first_row"] = p.part.firstRow;
    j["rows"] = p.part.samples();
    return j;
}

} // namespace

int runPredictCommand(const QStringList& arguments) {
    QCommandLineParser parser;
    addPredictOptions(parser);
    parseOrThrow(parser, arguments, 2, 2);
    const QString modelPath = parser.positionalArguments().at(1);
    const QString sessionPath = parser.positionalArguments().at(2);
    const auto registry = makeRegistry(parser);

    koopman::SavedModel saved = loadModelArgument(modelPath, *registry);
    const koopman::Session session = loadSessionArgument(sessionPath, parser);
    try {
        koopman::checkChannels(saved, session);
    } catch (const koopman::InputError& e) {
        throw CliError(sessionPath.toStdString() + ": " + e.what());
    }
    const QString runName = parser.value(QStringLiteral("run"));
    if (parser.isSet(QStringLiteral("run"))) {
        std::string names;
        bool found = false;
        for (const koopman::Run& r : session.runs) {
            names += (names.empty() ? "" : ", ") + r.name;
            found = found || r.name == runName.toStdString();
        }
        if (!found)
            throw CliError("--run: no run '" + runName.toStdString() + "' in the session (runs: " +
                           names + ")");
    }

    std::vector<PredictedPart> parts;
    koopman::PartSetScore train, test;
    try {
        parts = predictParts(saved, session, runName);
        train = scoreRole(saved, parts, koopman::PartRole::Train);
        test = scoreRole(saved, parts, koopman::PartRole::Test);
    } catch (const koopman::InputError& e) {
        throw CliError(e.what());
    }
    if (parser.isSet(QStringLiteral("out"))) {
        const std::string file = parser.value(QStringLiteral("out")).toStdString();
        try {
            writeTraces(file, saved, parts);
        } catch (const std::exception& e) {
            throw CliError("--out: " + file + ": " + e.what());
        }
    }

    if (parser.isSet(QStringLiteral("json"))) {
        nlohmann::json j{{"model", modelPath.toStdString()},
                         {"model_id", saved.modelId},
                         {"session", session.name},
                         {"train", koopman::toJson(train)},
                         {"test", koopman::toJson(test)},
                         {"parts", nlohmann::json::array()}};
        if (!saved.basisId.empty())
            j["basis"] = saved.basisId;
        for (const PredictedPart& p : parts)
            j["parts"].push_back(partJson(p));
        printJson(j);
        return 0;
    }
    std::printf("%s on %s (%s%s)\n\n", modelPath.toLocal8Bit().constData(),
                session.name.c_str(), saved.modelId.c_str(),
                saved.basisId.empty() ? "" : (" / " + saved.basisId).c_str());
    printScoreTable({{"train", &train}, {"test", &test}});
    std::printf("\n%-16s %-5s %-6s %9s %-10s %12s %9s\n", "run", "part", "role", "first_row",
                "status", "NRMSE", "samples");
    for (const PredictedPart& p : parts)
        std::printf("%-16s %-5d %-6s %9lld %-10s %12s %9lld\n", p.part.run.c_str(), p.indexInRun,
                    roleName(p.part.role), static_cast<long long>(p.part.firstRow),
                    koopman::toString(p.score.status),
                    nrmseCell(p.score.status, p.score.nrmse).c_str(),
                    static_cast<long long>(p.score.samples));
    return 0;
}

} // namespace kwcli
