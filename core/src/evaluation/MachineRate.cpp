#include "koopman/evaluation/MachineRate.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"
#include "koopman/models/Blas.h"
#include "koopman/models/BlasThreads.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace koopman {

namespace {

using Clock = std::chrono::steady_clock;

/// The "model name" line of /proc/cpuinfo, or "" where there is none.
std::string cpuModel() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            if (colon != std::string::npos)
                return line.substr(line.find_first_not_of(' ', colon + 1));
        }
    }
    return {};
}

/// Fastest of three runs of `run`, in seconds (the first run also warms the caches and
/// starts the threads, which is why it is not the only one).
template <typename Run> double bestOfThree(const Run& run) {
    double best = 1e300;
    for (int i = 0; i < 3; ++i) {
        const auto start = Clock::now();
        run();
        best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
    }
    return std::max(best, 1e-9);
}

/// KOOPMAN_FLOPS_RATE as a positive finite number, or 0.
double environmentRate() {
    const char* text = std::getenv("KOOPMAN_FLOPS_RATE");
    if (!text || !*text)
        return 0.0;
    char* end = nullptr;
    const double rate = std::strtod(text, &end);
    return (end && *end == '\0' && std::isfinite(rate) && rate > 0.0) ? rate : 0.0;
}

/// A cached rate and the load per core the machine had when it was measured (0 for a cache
/// that does not say: one written before the load was kept, taken as measured quiet).
struct CachedRate {
    double rate = 0.0;
    double loadPerCore = 0.0;
};

CachedRate cachedRate(const std::string& cacheFile, const std::string& key) {
    // A cache that is missing, not a regular file, too large, too deep or not JSON is just
    // not used: the rate is measured again.
    nlohmann::json j;
    try {
        j = readJsonFile(cacheFile, std::uintmax_t(1) << 20, cacheFile);
    } catch (const InputError&) {
        return {};
    }
    if (!j.is_object() || j.value("key", std::string()) != key || !j.contains("flops_per_second") ||
        !j["flops_per_second"].is_number())
        return {};
    const double rate = j["flops_per_second"].get<double>();
    if (!std::isfinite(rate) || rate <= 0.0)
        return {};
    double load = 0.0;
    if (j.contains("load_per_core") && j["load_per_core"].is_number())
        load = j["load_per_core"].get<double>();
    return {rate, std::isfinite(load) && load > 0.0 ? load : 0.0};
}

void writeCache(const std::string& cacheFile, const std::string& key, double rate,
                double loadPerCore) {
    std::error_code ec;
    const std::filesystem::path path(cacheFile);
    if (path.has_parent_path())
        std::filesystem::create_directories(path.parent_path(), ec);
    // Written beside and renamed, so that two processes measuring at once never leave a
    // half-written file for a third to read.
    const std::filesystem::path partial = path.string() + ".partial";
    {
        std::ofstream out(partial);
        if (!out)
            return;
        out << nlohmann::json{{"key", key},
                              {"flops_per_second", rate},
                              {"load_per_core", loadPerCore}}
                   .dump(2)
            << '\n';
        if (!out)
            return;
    }
    std::filesystem::rename(partial, path, ec);
}

} // namespace

std::string machineRateKey() {
    return blas::libraryInfo() + "; cores " +
           std::to_string(std::max(1u, std::thread::hardware_concurrency())) + "; " + cpuModel();
}

double measureFlopsRate() {
    using blas::Op;
    const Index k = 4096, n = 1024;
    const Matrix block = Matrix::Random(k, n);
    Matrix gram = Matrix::Zero(n, n);
    const double syrk = double(k) * double(n) * double(n) /
                        bestOfThree([&] { blas::syrkLower(Op::Transpose, block, gram, 0.0); });
    const Matrix a = Matrix::Random(n, n);
    const Matrix b = Matrix::Random(n, n);
    Matrix c(n, n);
    const double gemm = 2.0 * double(n) * double(n) * double(n) /
                        bestOfThree([&] { blas::gemm(Op::None, a, Op::None, b, c); });
    return std::min(syrk, gemm);
}

double loadPerCore() {
    std::ifstream in("/proc/loadavg");
    double oneMinute = 0.0;
    if (!(in >> oneMinute) || !std::isfinite(oneMinute) || oneMinute < 0.0)
        return 0.0;
    return oneMinute / double(std::max(1u, std::thread::hardware_concurrency()));
}

MachineRate knownMachineRate(const std::string& cacheFile) {
    if (const double rate = environmentRate(); rate > 0.0)
        return {rate, "KOOPMAN_FLOPS_RATE"};
    if (!cacheFile.empty())
        if (const CachedRate cached = cachedRate(cacheFile, machineRateKey()); cached.rate > 0.0)
            return {cached.rate, "cached"};
    return {};
}

MachineRate machineRate(const std::string& cacheFile) {
    return machineRate(cacheFile, loadPerCore());
}

MachineRate machineRate(const std::string& cacheFile, double loadNow) {
    if (const double rate = environmentRate(); rate > 0.0)
        return {rate, "KOOPMAN_FLOPS_RATE"};
    const std::string key = machineRateKey();
    const CachedRate cached = cacheFile.empty() ? CachedRate{} : cachedRate(cacheFile, key);
    // A rate measured while other work shared the cores is a fraction of the machine's (a
    // first run during a build cached a quarter of this machine's rate, and the guard then
    // refused sweep cells that take minutes). It is used until the machine is quiet, then
    // measured again; the larger of the two is kept.
    const bool measuredBusy = cached.loadPerCore > kBusyLoadPerCore;
    if (cached.rate > 0.0 && !(measuredBusy && loadNow <= kBusyLoadPerCore))
        return {cached.rate, "cached"};
    MachineRate measured{kNominalFlopsPerSecond, "nominal"};
    try {
        const double rate = measureFlopsRate();
        if (std::isfinite(rate) && rate > 0.0)
            measured = {rate, "measured"};
    } catch (const std::exception&) {
        // A BLAS that cannot run a calibration leaves the nominal rate, or the cached one.
        return cached.rate > 0.0 ? MachineRate{cached.rate, "cached"} : measured;
    }
    if (cached.rate > measured.flopsPerSecond)
        measured.flopsPerSecond = cached.rate;
    if (!cacheFile.empty())
        writeCache(cacheFile, key, measured.flopsPerSecond, std::max(0.0, loadNow));
    return measured;
}

double estimatedSeconds(double flops, double flopsPerSecond) {
    return flops / (flopsPerSecond > 0.0 ? flopsPerSecond : kNominalFlopsPerSecond);
}

std::string durationInWords(double seconds) {
    char text[64];
    if (!std::isfinite(seconds))
        return "longer than anyone can wait";
    if (seconds < 1.0)
        return "under a second";
    if (seconds < 90.0)
        std::snprintf(text, sizeof text, "about %.0f s", seconds);
    else if (seconds < 90.0 * 60.0)
        std::snprintf(text, sizeof text, "about %.0f min", seconds / 60.0);
    else if (seconds < 36.0 * 3600.0)
        std::snprintf(text, sizeof text, "about %.2g h", seconds / 3600.0);
    else
        std::snprintf(text, sizeof text, "about %.0f days", seconds / 86400.0);
    return text;
}

} // namespace koopman
