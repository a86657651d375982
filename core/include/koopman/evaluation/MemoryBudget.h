#pragma once
/// @file MemoryBudget.h
/// @brief The memory and time guard of a fit: one budget of bytes shared by every fit that
/// runs at the same time, so that parallel sweep cells never push the machine into swap.
#include "koopman/evaluation/MachineRate.h"
#include "koopman/models/Model.h"
#include "koopman/models/ModelConfig.h"

#include <condition_variable>
#include <mutex>
#include <string>

namespace koopman {

/// Share of MemAvailable a budget takes when the user sets no memory limit.
constexpr double kDefaultMemoryFraction = 0.7;

/// "49.2 GiB", "512 MiB", "930 bytes": binary units, three significant digits.
[[nodiscard]] std::string formatBytes(double bytes);

/// "123", "512K", "1.5M", "16G" (binary: K = 1024; "KB", "KiB", "MB", … also accepted, and a
/// trailing "B"). Throws InputError naming `option` for anything else or a value <= 0.
[[nodiscard]] double parseByteSize(const std::string& text,
                                   const std::string& option = "memory limit");

/// MemAvailable of /proc/meminfo in bytes (the free physical pages where that file is
/// missing); 0 when neither can be read.
[[nodiscard]] double availableSystemMemory();

/// @brief A thread-safe pool of bytes that concurrent fits reserve before they allocate.
///
/// A fit whose estimate exceeds the total is refused at once (it could never run); one that
/// fits the total but not what is free now waits until other fits release theirs. Share one
/// budget between threads by pointer; it is neither copyable nor movable.
class MemoryBudget {
public:
    /// A budget of `totalBytes` (> 0); `source` says where the number comes from, for
    /// messages ("the memory limit", "70% of MemAvailable").
    MemoryBudget(double totalBytes, std::string source);
    /// kDefaultMemoryFraction of availableSystemMemory() (4 GiB when that is unknown).
    [[nodiscard]] static double systemDefaultBytes();

    MemoryBudget(const MemoryBudget&) = delete;
    MemoryBudget& operator=(const MemoryBudget&) = delete;

    /// @brief Bytes held by one fit; released when destroyed (move-only).
    class Reservation {
    public:
        Reservation() = default;
        Reservation(Reservation&& o) noexcept;
        Reservation& operator=(Reservation&& o) noexcept;
        Reservation(const Reservation&) = delete;
        Reservation& operator=(const Reservation&) = delete;
        ~Reservation();
        void release();
        [[nodiscard]] double bytes() const { return bytes_; }

    private:
        friend class MemoryBudget;
        Reservation(MemoryBudget* budget, double bytes) : budget_(budget), bytes_(bytes) {}
        MemoryBudget* budget_ = nullptr;
        double bytes_ = 0.0;
    };

    /// True when `bytes` can ever be reserved (<= total).
    [[nodiscard]] bool canEverFit(double bytes) const { return bytes <= total_; }

    /// Reserves `bytes`, waiting while other reservations leave too little free. Throws
    /// RefusedError (with `refusalMessage`) when bytes > total, and CancelledError when
    /// `cancel` is set while waiting.
    [[nodiscard]] Reservation reserve(double bytes, CancelFlag cancel = nullptr);

    /// The guard's one-line refusal: what the fit needs, why (the estimate's breakdown and
    /// `what`), what is available, and what to do instead.
    [[nodiscard]] std::string refusalMessage(const ResourceEstimate& estimate,
                                             const std::string& what) const;

    [[nodiscard]] double total() const { return total_; }
    [[nodiscard]] const std::string& source() const { return source_; }
    /// Bytes reserved right now by all fits.
    [[nodiscard]] double reserved() const;

private:
    void giveBack(double bytes);

    const double total_;
    const std::string source_;
    mutable std::mutex mutex_;
    std::condition_variable released_;
    double reserved_ = 0.0;
};

} // namespace koopman
