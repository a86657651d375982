#include "koopman/evaluation/MemoryBudget.h"

#include "koopman/Error.h"

#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace koopman {

std::string formatBytes(double bytes) {
    static const std::array<const char*, 6> units{"bytes", "KiB", "MiB", "GiB", "TiB", "PiB"};
    std::size_t unit = 0;
    double value = bytes;
    while (value >= 1024.0 && unit + 1 < units.size()) {
        value /= 1024.0;
        ++unit;
    }
    char buffer[64];
    if (unit == 0)
        std::snprintf(buffer, sizeof buffer, "%.0f bytes", value);
    else if (unit + 1 == units.size() && value >= 1024.0)
        std::snprintf(buffer, sizeof buffer, "%.3g %s", value, units[unit]);
    else
        std::snprintf(buffer, sizeof buffer, value < 10 ? "%.2f %s" : value < 100 ? "%.1f %s" : "%.0f %s",
                      value, units[unit]);
    return buffer;
}

double parseByteSize(const std::string& text, const std::string& option) {
    const auto bad = [&]() {
        return InputError(option + ": expected a size in bytes such as 512M or 16G, got '" + text +
                          "'");
    };
    std::size_t used = 0;
    double value = 0.0;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        throw bad();
    }
    std::string suffix = text.substr(used);
    for (char& c : suffix)
        c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    double factor = 1.0;
    if (suffix.empty() || suffix == "B") {
    } else if (suffix == "K" || suffix == "KB" || suffix == "KIB") {
        factor = 1024.0;
    } else if (suffix == "M" || suffix == "MB" || suffix == "MIB") {
        factor = 1024.0 * 1024.0;
    } else if (suffix == "G" || suffix == "GB" || suffix == "GIB") {
        factor = 1024.0 * 1024.0 * 1024.0;
    } else if (suffix == "T" || suffix == "TB" || suffix == "TIB") {
        factor = 1024.0 * 1024.0 * 1024.0 * 1024.0;
    } else {
        throw bad();
    }
    if (!std::isfinite(value) || value <= 0.0)
        throw bad();
    return value * factor;
}

double availableSystemMemory() {
    std::ifstream meminfo("/proc/meminfo");
    std::string line;
    while (std::getline(meminfo, line)) {
        if (line.rfind("MemAvailable:", 0) != 0)
            continue;
        std::istringstream fields(line.substr(13));
        double kib = 0.0;
        if (fields >> kib && kib > 0.0)
            return kib * 1024.0;
    }
#ifdef _SC_AVPHYS_PAGES
    const long pages = sysconf(_SC_AVPHYS_PAGES);
    const long pageSize = sysconf(_SC_PAGESIZE);
    if (pages > 0 && pageSize > 0)
        return static_cast<double>(pages) * static_cast<double>(pageSize);
#endif
    return 0.0;
}

double MemoryBudget::systemDefaultBytes() {
    const double available = availableSystemMemory();
    return available > 0.0 ? kDefaultMemoryFraction * available : 4.0 * 1024 * 1024 * 1024;
}

MemoryBudget::MemoryBudget(double totalBytes, std::string source)
    : total_(totalBytes), source_(std::move(source)) {
    if (!(totalBytes > 0.0) || !std::isfinite(totalBytes))
        throw InputError("memory budget (" + source_ + "): expected a positive number of bytes");
}

double MemoryBudget::reserved() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return reserved_;
}

std::string MemoryBudget::refusalMessage(const ResourceEstimate& estimate,
                                         const std::string& what) const {
    std::string why = estimate.breakdown;
    if (!what.empty())
        why = why.empty() ? what : what + "; " + why;
    return "fit needs " + formatBytes(estimate.bytes) + (why.empty() ? "" : " (" + why + ")") +
           " but " + formatBytes(total_) + " are available (" + source_ +
           "); use a smaller degree or a sparser basis (sparse-fourier)";
}

MemoryBudget::Reservation MemoryBudget::reserve(double bytes, CancelFlag cancel) {
    if (!(bytes >= 0.0))
        bytes = 0.0;
    if (bytes > total_)
        throw RefusedError("fit needs " + formatBytes(bytes) + " but " + formatBytes(total_) +
                           " are available (" + source_ + ")");
    std::unique_lock<std::mutex> lock(mutex_);
    // Waiting only makes sense while others hold bytes: once none are held, anything up to
    // the total fits, so this can not wait forever.
    while (reserved_ + bytes > total_ && reserved_ > 0.0) {
        if (cancel && cancel->load())
            throw CancelledError("cancelled while waiting for memory");
        released_.wait_for(lock, std::chrono::milliseconds(100));
    }
    reserved_ += bytes;
    return Reservation(this, bytes);
}

void MemoryBudget::giveBack(double bytes) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        reserved_ = std::max(0.0, reserved_ - bytes);
    }
    released_.notify_all();
}

MemoryBudget::Reservation::Reservation(Reservation&& o) noexcept
    : budget_(o.budget_), bytes_(o.bytes_) {
    o.budget_ = nullptr;
    o.bytes_ = 0.0;
}

MemoryBudget::Reservation& MemoryBudget::Reservation::operator=(Reservation&& o) noexcept {
    if (this != &o) {
        release();
        budget_ = o.budget_;
        bytes_ = o.bytes_;
        o.budget_ = nullptr;
        o.bytes_ = 0.0;
    }
    return *this;
}

MemoryBudget::Reservation::~Reservation() { release(); }

void MemoryBudget::Reservation::release() {
    if (budget_)
        budget_->giveBack(bytes_);
    budget_ = nullptr;
    bytes_ = 0.0;
}

} // namespace koopman
