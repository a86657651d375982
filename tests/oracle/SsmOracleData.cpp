// ssm_oracle_data SESSION OUTDIR: writes what the SLICOT oracle (tests/oracle/ssm_oracle.m)
// identifies from and scores on, exactly as the SSM sees it in runFit: the session cut into
// parts (split and gaps, METHOD.md §1), scaled with the training extremes (§2), and the pooled
// training means of the scaled inputs and outputs removed (§6). One CSV per part,
// `u1..um,y1..yn` in deviation units with round-trip precision, and parts.json listing them.
#include "koopman/data/Part.h"
#include "koopman/data/SessionIo.h"
#include "koopman/prep/Scaling.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace koopman;

namespace {

void writePart(const std::filesystem::path& file, const Part& part, const RowVector& uMean,
               const RowVector& yMean) {
    std::FILE* out = std::fopen(file.string().c_str(), "w");
    if (!out)
        throw std::runtime_error("cannot write " + file.string());
    for (Index k = 0; k < part.samples(); ++k) {
        for (Index j = 0; j < part.u.cols(); ++j)
            std::fprintf(out, "%s%.17g", j ? "," : "", part.u(k, j) - uMean(j));
        for (Index j = 0; j < part.y.cols(); ++j)
            std::fprintf(out, ",%.17g", part.y(k, j) - yMean(j));
        std::fprintf(out, "\n");
    }
    std::fclose(out);
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: ssm_oracle_data SESSION OUTDIR\n");
        return 2;
    }
    try {
        const Session session = loadSession(argv[1]);
        const std::filesystem::path outDir = argv[2];
        std::filesystem::create_directories(outDir);
        const std::vector<Part> train = partsOf(session, PartRole::Train);
        const std::vector<Part> test = partsOf(session, PartRole::Test);
        const Scaling scaling = Scaling::fromParts(train, session.inputs, session.outputs);

        // The pooled means of StateSpaceModel::fit: every scaled training sample of every part.
        RowVector uSum = RowVector::Zero(session.inputCount());
        RowVector ySum = RowVector::Zero(session.outputCount());
        Index total = 0;
        std::vector<Part> scaledTrain, scaledTest;
        for (const Part& p : train) {
            scaledTrain.push_back(scaling.scalePart(p));
            uSum += scaledTrain.back().u.colwise().sum();
            ySum += scaledTrain.back().y.colwise().sum();
            total += p.samples();
        }
        for (const Part& p : test)
            scaledTest.push_back(scaling.scalePart(p));
        const RowVector uMean = uSum / static_cast<double>(total);
        const RowVector yMean = ySum / static_cast<double>(total);

        nlohmann::json manifest;
        manifest["session"] = session.name;
        manifest["inputs"] = session.inputCount();
        manifest["outputs"] = session.outputCount();
        manifest["input_mean"] = std::vector<double>(uMean.data(), uMean.data() + uMean.size());
        manifest["output_mean"] = std::vector<double>(yMean.data(), yMean.data() + yMean.size());
        manifest["parts"] = nlohmann::json::array();
        int index = 0;
        for (const auto* set : {&scaledTrain, &scaledTest})
            for (const Part& p : *set) {
                const std::string file = "part-" + std::to_string(++index) + ".csv";
                writePart(outDir / file, p, uMean, yMean);
                manifest["parts"].push_back({{"file", file},
                                             {"role", set == &scaledTrain ? "train" : "test"},
                                             {"run", p.run},
                                             {"first_row", p.firstRow},
                                             {"samples", p.samples()}});
            }
        std::ofstream(outDir / "parts.json") << manifest.dump(1) << "\n";
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ssm_oracle_data: %s\n", e.what());
        return 1;
    }
    return 0;
}
