#pragma once
/// @file Error.h
/// @brief Typed exceptions of the core. Every message names the place (file, run, row,
/// column, channel, field) so that the CLI can print it as its one-line error.
#include <stdexcept>
#include <string>

namespace koopman {

/// Bad user input: a malformed file, a session that breaks METHOD.md §1, a bad option.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A request the engine can not honour (e.g. a fit the memory guard refuses).
class RefusedError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The user cancelled a running fit (thrown between blocks, or while it waits for memory).
/// Its own type, not a refusal: a cancelled fit is reported as failed, reason "cancelled"
/// (statusOf in koopman/evaluation/FitStatusOf.h).
class CancelledError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A numerical failure inside a fit (singular system where none was expected, ...).
class NumericalError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace koopman
