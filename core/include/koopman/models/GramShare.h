#pragma once
/// @file GramShare.h
/// @brief One streamed Gram for the fits of a sweep that differ only in the ridge λ: their
/// regressors, targets and rows are the same, so RᵀR, RᵀT (and, for the ridge fits' record,
/// the Gram's eigenvalues) are too. The first such fit streams them; the others take them
/// and only solve. Nothing else is shared: the hold-out fit and the refit of a cell scale
/// their data differently (METHOD.md §2), so they are two keys.
#include "koopman/Types.h"
#include "koopman/models/RegressionDiagnostics.h"

#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

namespace koopman {

/// What a streamed Gram-form fit learned before its solve.
struct SharedGram {
    Index rows = 0;
    Matrix gram;  ///< RᵀR, both triangles
    Matrix cross; ///< RᵀT
    std::optional<ColumnRanges> ranges; ///< when the fit that streamed it kept diagnostics

    /// The Gram's eigenvalues (ascending), computed once by `compute` for every ridge fit
    /// that records them; a second caller waits for the first instead of computing again.
    const Vector& eigenvalues(const std::function<Vector()>& compute) const;

private:
    mutable std::once_flag once_;
    mutable Vector eigenvalues_;
};

class GramShare {
public:
    /// `users` fits will ask for `key`: the entry is kept until the last of them took it.
    /// A key never announced is not shared.
    void expect(const std::string& key, int users);
    /// The Gram stored under `key` when `fits` says it is this fit's problem's, else null;
    /// counts this fit as one of the key's users either way. While another fit of the key
    /// streams it, waits for that fit's store or abandon (so no Gram is streamed twice).
    /// `streamHere` (optional) is set when this fit is to stream the key's Gram: it must then
    /// call store, or abandon if it cannot (an exception, a cancel).
    [[nodiscard]] std::shared_ptr<const SharedGram>
    take(const std::string& key, const std::function<bool(const SharedGram&)>& fits,
         bool* streamHere = nullptr);
    /// Stores what the first fit of `key` streamed (a later store of the same key is dropped:
    /// both streamed the same bits) and wakes the fits that wait for it.
    void store(const std::string& key, std::shared_ptr<const SharedGram> gram);
    /// The fit that was to stream `key`'s Gram will not: a waiting fit streams it instead.
    void abandon(const std::string& key);
    /// Grams streamed into the share so far (what the fits of its keys did not repeat).
    [[nodiscard]] int stored() const;
    /// Fits that took a stored Gram instead of streaming their own.
    [[nodiscard]] int reused() const;

private:
    struct Entry {
        int usersLeft = 0;
        bool streaming = false; ///< a fit of the key is streaming its Gram now
        std::shared_ptr<const SharedGram> gram;
    };
    mutable std::mutex mutex_;
    std::condition_variable streamed_;
    std::map<std::string, Entry> entries_;
    int stored_ = 0;
    int reused_ = 0;
};

/// While alive, Gram-form fits on this thread take and store their Gram in `share` under
/// `key` (fitLeastSquares reads it). Null `share`: no sharing.
class GramShareScope {
public:
    GramShareScope(GramShare* share, std::string key);
    ~GramShareScope();
    GramShareScope(const GramShareScope&) = delete;
    GramShareScope& operator=(const GramShareScope&) = delete;

    /// The scope of this thread, or null.
    [[nodiscard]] static const GramShareScope* current();
    GramShare* share() const { return share_; }
    const std::string& key() const { return key_; }

private:
    GramShare* share_;
    std::string key_;
    const GramShareScope* outer_;
};

} // namespace koopman
