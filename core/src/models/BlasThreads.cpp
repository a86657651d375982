#include "koopman/models/BlasThreads.h"

#include <algorithm>
#include <atomic>
#include <thread>

namespace koopman {

namespace {

int everyCore() {
    const unsigned cores = std::thread::hardware_concurrency();
    return cores == 0 ? 1 : static_cast<int>(cores);
}

std::atomic<int>& threadCount() {
    static std::atomic<int> count{everyCore()};
    return count;
}

} // namespace

int blasThreadsPerCell(int cores, int cells) {
    return std::max(1, std::max(1, cores) / std::max(1, cells));
}

int blasThreads() {
    return threadCount().load();
}

ScopedBlasThreads::ScopedBlasThreads(int threads) : previous_(blasThreads()) {
    threadCount() = std::max(1, threads);
}

ScopedBlasThreads::~ScopedBlasThreads() {
    threadCount() = previous_;
}

} // namespace koopman
