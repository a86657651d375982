// The engine without Qt: the conformance cases of tests/data/conformance that need no extra
// option, run through runFit over the core's own factories (CoreFactories.h: the same classes
// the plugins instantiate). A plain C++ program, not a Qt Test suite, so that it builds and
// runs in the core-only build (KW_CORE_ONLY=ON), where no Qt is found; it runs in the normal
// build too. Exit 0 when every checked number matches, 1 otherwise (each mismatch printed).
#include "CoreFactories.h"

#include "koopman/data/SessionIo.h"
#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/Score.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

using nlohmann::json;

int failures = 0;

void check(bool ok, const std::string& what) {
    if (!ok) {
        ++failures;
        std::fprintf(stderr, "FAIL: %s\n", what.c_str());
    }
}

/// NRMSE values are far below 1: a true relative tolerance.
bool nearRelative(double a, double b, double tol) {
    return std::abs(a - b) <= tol * std::abs(b);
}

void checkSet(const std::string& label, const koopman::PartSetScore& got, const json& expected) {
    check(koopman::toString(got.status) == expected["status"].get<std::string>(),
          label + ": status " + koopman::toString(got.status) + ", expected " +
              expected["status"].get<std::string>());
    check(got.samples == expected["samples"].get<koopman::Index>(),
          label + ": samples " + std::to_string(got.samples) + ", expected " +
              expected["samples"].dump());
    if (expected["nrmse"].is_number())
        check(got.nrmse && nearRelative(*got.nrmse, expected["nrmse"].get<double>(), 1e-6),
              label + ": nrmse " + (got.nrmse ? std::to_string(*got.nrmse) : "null") +
                  ", expected " + expected["nrmse"].dump());
}

} // namespace

int main() {
    const std::filesystem::path dir = std::filesystem::path(KW_TEST_DATA_DIR) / "conformance";
    std::ifstream in(dir / "expected.json");
    if (!in) {
        std::fprintf(stderr, "FAIL: cannot read %s\n", (dir / "expected.json").c_str());
        return 1;
    }
    const json expected = json::parse(in);
    const koopman::Session session = koopman::loadSession(dir / "pendulum-session");
    const koopman::PluginLookup lookup = kwtest::coreLookup();

    int checked = 0;
    for (const json& c : expected["results"]) {
        // The plain cases: the options of the others are the schema's business, and the
        // sensitive ones (diverging free runs) are the Qt suite's (test_conformance).
        if (!c["args"].empty() || c["sensitive"].get<bool>())
            continue;
        koopman::FitRequest request;
        request.config.model = c["model"].get<std::string>();
        request.config.basis = c["basis"].get<std::string>();
        request.config.delays = c["delays"].get<int>();
        request.config.basisParams = {{"degree", c["degree"].get<int>()}};
        const std::string label =
            request.config.basis + "/" + request.config.model + " degree " + c["degree"].dump();
        const koopman::FitOutcome out = koopman::runFit(session, request, lookup);
        check(out.dims.basisDim && *out.dims.basisDim == c["basis_dim"].get<std::uint64_t>(),
              label + ": basis_dim");
        check(out.dims.regressorDim == c["regressor_dim"].get<std::uint64_t>(),
              label + ": regressor_dim");
        checkSet(label + " train", out.train, c["train"]);
        checkSet(label + " test", out.test, c["test"]);
        ++checked;
    }
    check(checked >= 5, "only " + std::to_string(checked) + " conformance cases checked");
    std::printf("%d conformance cases through the Qt-free engine, %d failures\n", checked,
                failures);
    return failures == 0 ? 0 : 1;
}
