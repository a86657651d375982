#pragma once
/// @file ProgressLine.h
/// @brief The one progress line of a long `fit` or `sweep` on stderr: what is running, how
/// far, how long it has run and about how long is left, rewritten in place. Only on a
/// terminal: when stderr is a file or a pipe nothing is written, so logs and `--json`
/// output stay clean. Nothing either for work that ends within the first second.
#include <chrono>
#include <cstdio>
#include <string>

namespace kwcli {

class ProgressLine {
public:
    /// `enabled` false (quiet, or stderr not a terminal) makes every call a no-op; nothing
    /// is drawn before `showAfter` has passed.
    explicit ProgressLine(bool enabled,
                          std::chrono::milliseconds showAfter = std::chrono::milliseconds(1000));
    /// Ends the line if one was drawn.
    ~ProgressLine();
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;

    /// True when stderr is a terminal (isatty).
    [[nodiscard]] static bool stderrIsTerminal();

    /// `what` is `fraction` (0…1) done. Redrawn at most ten times a second. A fraction below
    /// the last one starts a new stage: the time left is extrapolated from that stage only.
    void update(const std::string& what, double fraction);
    /// Ends the line (the next output starts on a fresh one).
    void finish();

    /// The text of a line, for tests: "[what] 42% · 0:12 elapsed · about 0:17 left", the
    /// time left extrapolated from `stageSeconds` spent on this `fraction`.
    [[nodiscard]] static std::string format(const std::string& what, double fraction,
                                            double elapsedSeconds, double stageSeconds);

private:
    using Clock = std::chrono::steady_clock;
    bool enabled_;
    std::chrono::milliseconds showAfter_;
    bool drawn_ = false;
    Clock::time_point start_;
    Clock::time_point stageStart_;
    Clock::time_point lastDraw_;
    double lastFraction_ = 0.0;
};

} // namespace kwcli
