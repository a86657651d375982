/// METHOD.md §1 checks of a loaded session: errors that name the place, warnings that count.
#include "NumberText.h"
#include "RunFiles.h"
#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"
#include "koopman/data/SessionIo.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace koopman {

namespace {

/// Validation's own warnings start with these, so that validating again replaces them.
const std::string kSamplingTag = "sampling: ";
const std::string kUnusableTag = "unusable run: ";

void checkChannels(const Session& s) {
    const std::string place =
        s.source.empty() ? "session: " : printable(s.source.generic_string()) + ": ";
    if (s.outputs.empty())
        throw InputError(place + "the session has no output channel");
    if (s.inputs.empty())
        throw InputError(place + "the session has no input channel");
    std::set<std::string> names{"t"};
    for (const ChannelList* list : {&s.inputs, &s.outputs, &s.aux})
        for (const Channel& c : *list) {
            if (c.name.empty())
                throw InputError(place + "a channel has an empty name");
            if (!names.insert(c.name).second)
                throw InputError(place + "channel name '" + printable(c.name) +
                                 "' is used twice (or is the time column 't')");
        }
}

/// The row of a sample as a message names it: the CSV line (header = row 1) when the run
/// comes from a CSV file, otherwise the 0-based sample index alone.
std::string samplePlace(const Run& run, Index k) {
    if (run.file.empty())
        return "sample " + std::to_string(k);
    return "row " + std::to_string(k + 2) + " (sample " + std::to_string(k) + ")";
}

void checkShapes(const Session& s, const Run& run, const std::string& place) {
    const Index k = run.samples();
    const Index m = s.inputCount(), n = s.outputCount(), a = static_cast<Index>(s.aux.size());
    auto mismatch = [&](const char* what, Index rows, Index cols, Index expectedCols) {
        throw InputError(place + ": " + what + " data are " + std::to_string(rows) + " x " +
                         std::to_string(cols) + ", expected " + std::to_string(k) + " x " +
                         std::to_string(expectedCols) + " (the session's channel count)");
    };
    if (run.u.rows() != k || run.u.cols() != m)
        mismatch("input", run.u.rows(), run.u.cols(), m);
    if (run.y.rows() != k || run.y.cols() != n)
        mismatch("output", run.y.rows(), run.y.cols(), n);
    if (a > 0 ? (run.aux.rows() != k || run.aux.cols() != a) : run.aux.cols() != 0)
        mismatch("aux", run.aux.rows(), run.aux.cols(), a);
}

void checkValues(const Session& s, const Run& run, const std::string& place) {
    const Index k = run.samples();
    for (Index r = 0; r < k; ++r) {
        if (!std::isfinite(run.t(r)))
            throw InputError(place + ", " + samplePlace(run, r) + ", column 't': time " +
                             detail::formatNumber(run.t(r)) + " is not a finite number");
        if (r > 0 && !(run.t(r) > run.t(r - 1)))
            throw InputError(place + ", " + samplePlace(run, r) + ", column 't': time " +
                             detail::formatNumber(run.t(r)) +
                             " does not increase (previous sample at " +
                             detail::formatNumber(run.t(r - 1)) + ")");
    }
    const std::pair<const Matrix*, const ChannelList*> blocks[] = {
        {&run.u, &s.inputs}, {&run.y, &s.outputs}, {&run.aux, &s.aux}};
    for (const auto& [data, channels] : blocks)
        for (Index c = 0; c < data->cols(); ++c)
            for (Index r = 0; r < k; ++r)
                if (!std::isfinite((*data)(r, c)))
                    throw InputError(place + ", " + samplePlace(run, r) + ", column '" +
                                     printable((*channels)[static_cast<std::size_t>(c)].name) +
                                     "': value " +
                                     detail::formatNumber((*data)(r, c)) +
                                     " is not a finite number");
}

void checkCuts(const Run& run, const std::string& place) {
    const std::size_t k = static_cast<std::size_t>(run.samples());
    if (run.role == RunRole::Split && (run.split == 0 || run.split >= k))
        throw InputError(place + ": split " + std::to_string(run.split) +
                         " is outside (0, K) for its K = " + std::to_string(k) +
                         " samples: both parts need at least one sample");
    for (std::size_t i = 0; i < run.gaps.size(); ++i) {
        const std::size_t g = run.gaps[i];
        if (k < 2 || g >= k - 1)
            throw InputError(place + ": gaps[" + std::to_string(i) + "] = " + std::to_string(g) +
                             " is out of range: a gap follows a row 0 … K-2 = " +
                             (k < 2 ? std::string("(none)") : std::to_string(k - 2)));
        if (i > 0 && g <= run.gaps[i - 1])
            throw InputError(place + ": gaps must increase, but gaps[" + std::to_string(i) +
                             "] = " + std::to_string(g) + " follows " +
                             std::to_string(run.gaps[i - 1]));
    }
}

void warnAboutSampling(Session& s) {
    const double ts = medianSamplePeriod(s);
    if (!(ts > 0.0))
        return;
    if (s.samplePeriod > 0.0 && std::abs(ts - s.samplePeriod) > 0.05 * s.samplePeriod)
        s.warnings.push_back(kSamplingTag + "the median step " + detail::formatNumber(ts) +
                             " s is more than 5% away from the nominal sample_period " +
                             detail::formatNumber(s.samplePeriod) + " s");
    std::size_t steps = 0, off = 0;
    double worst = 0.0;
    const Run* worstRun = nullptr;
    Index worstSample = 0;
    for (const Run& run : s.runs) {
        const std::set<std::size_t> gaps(run.gaps.begin(), run.gaps.end());
        for (Index k = 0; k + 1 < run.samples(); ++k) {
            // A declared gap is a known hole, not jitter: it is not counted.
            if (gaps.count(static_cast<std::size_t>(k)))
                continue;
            ++steps;
            const double deviation = std::abs(run.t(k + 1) - run.t(k) - ts) / ts;
            if (deviation <= 0.25)
                continue;
            ++off;
            if (deviation > worst) {
                worst = deviation;
                worstRun = &run;
                worstSample = k + 1;
            }
        }
    }
    if (off > 0)
        s.warnings.push_back(
            kSamplingTag + std::to_string(off) + " of " + std::to_string(steps) +
            " steps are more than 25% away from Ts = " + detail::formatNumber(ts) +
            " s; the worst is in run '" + printable(worstRun->name) + "' at sample " +
            std::to_string(worstSample) + " (step " +
            detail::formatNumber(worstRun->t(worstSample) - worstRun->t(worstSample - 1)) + " s)");
}

} // namespace

double medianSamplePeriod(const Session& session) {
    std::vector<double> steps;
    for (const Run& run : session.runs)
        for (Index k = 0; k + 1 < run.samples(); ++k)
            steps.push_back(run.t(k + 1) - run.t(k));
    if (steps.empty())
        return 0.0;
    const std::size_t mid = steps.size() / 2;
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(mid), steps.end());
    const double upper = steps[mid];
    if (steps.size() % 2 == 1)
        return upper;
    const double lower =
        *std::max_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(mid));
    return (lower + upper) / 2.0;
}

void validateSession(Session& session) {
    session.warnings.erase(
        std::remove_if(session.warnings.begin(), session.warnings.end(),
                       [](const std::string& w) {
                           return w.rfind(kSamplingTag, 0) == 0 || w.rfind(kUnusableTag, 0) == 0;
                       }),
        session.warnings.end());
    checkChannels(session);
    std::set<std::string> names;
    for (const Run& run : session.runs) {
        const std::string place = detail::runPlace(session, run);
        if (run.name.empty())
            throw InputError(place + ": a run has an empty name");
        if (!names.insert(run.name).second)
            throw InputError(place + ": the run name '" + printable(run.name) + "' is used twice");
    }
    // A run that breaks §1 is marked unusable (Run::problem) instead of refusing the whole
    // session: the others still load and fit. Only a session left without a usable run is
    // refused, with the first run's reason.
    std::size_t unusable = 0;
    const Run* firstBad = nullptr;
    for (Run& run : session.runs) {
        if (run.usable()) {
            const std::string place = detail::runPlace(session, run);
            try {
                checkShapes(session, run, place);
                if (run.samples() == 0 && !detail::isIncompleteRecording(run))
                    throw InputError(place + ": no samples");
                checkValues(session, run, place);
                checkCuts(run, place);
            } catch (const InputError& e) {
                detail::markUnusable(session, run, e.what());
            }
        }
        if (!run.usable()) {
            ++unusable;
            firstBad = firstBad ? firstBad : &run;
            session.warnings.push_back(kUnusableTag + run.problem);
        }
    }
    if (unusable > 0 && unusable == session.runs.size())
        throw InputError(firstBad->problem +
                         (unusable > 1 ? " (and the session's " + std::to_string(unusable - 1) +
                                             " other run" + (unusable > 2 ? "s are" : " is") +
                                             " unusable too)"
                                       : std::string()));
    warnAboutSampling(session);
}

} // namespace koopman
