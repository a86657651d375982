#include "cli/ProgressLine.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace kwcli {

namespace {

/// "0:07", "12:03", "2:05:09".
std::string clock(double seconds) {
    const long total = std::lround(std::max(0.0, seconds));
    char text[32];
    if (total >= 3600)
        std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", total / 3600, (total / 60) % 60,
                      total % 60);
    else
        std::snprintf(text, sizeof text, "%ld:%02ld", total / 60, total % 60);
    return text;
}

} // namespace

ProgressLine::ProgressLine(bool enabled, std::chrono::milliseconds showAfter)
    : enabled_(enabled), showAfter_(showAfter), start_(Clock::now()), stageStart_(start_),
      lastDraw_(start_) {}

ProgressLine::~ProgressLine() {
    finish();
}

bool ProgressLine::stderrIsTerminal() {
    return ::isatty(STDERR_FILENO) == 1;
}

std::string ProgressLine::format(const std::string& what, double fraction, double elapsed,
                                 double stageSeconds) {
    const double f = std::clamp(std::isfinite(fraction) ? fraction : 0.0, 0.0, 1.0);
    std::string line =
        what + " " + std::to_string(std::lround(100.0 * f)) + "% · " + clock(elapsed) + " elapsed";
    // The remaining time extrapolates the rate so far; until a little is done it is a guess.
    if (f >= 0.01 && f < 1.0)
        line += " · about " + clock(stageSeconds * (1.0 - f) / f) + " left";
    return line;
}

void ProgressLine::update(const std::string& what, double fraction) {
    if (!enabled_)
        return;
    const Clock::time_point now = Clock::now();
    const bool newStage = fraction < lastFraction_;
    if (newStage)
        stageStart_ = now;
    lastFraction_ = fraction;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double stage = std::chrono::duration<double>(now - stageStart_).count();
    // At most ten redraws a second, but a new stage always shows (a solve has no reports
    // after its start).
    if (now - start_ < showAfter_ ||
        (drawn_ && !newStage && now - lastDraw_ < std::chrono::milliseconds(100)))
        return;
    lastDraw_ = now;
    drawn_ = true;
    // \r and "erase to end of line": the line is rewritten in place.
    std::fprintf(stderr, "\r%s\033[K", format(what, fraction, elapsed, stage).c_str());
    std::fflush(stderr);
}

void ProgressLine::finish() {
    if (!drawn_)
        return;
    drawn_ = false;
    std::fprintf(stderr, "\n");
    std::fflush(stderr);
}

} // namespace kwcli
