// koopman-cli excite: prints the excitation of METHOD.md §9 as CSV, the signal the virtual
// rigs and the serial recorder are driven with, so a user can plot or reuse it elsewhere.
#include "cli/CliSupport.h"
#include "cli/Commands.h"

#include "koopman/Error.h"
#include "koopman/rigs/Excitation.h"

#include <climits>
#include <cstdio>
#include <limits>

namespace kwcli {

namespace {

void requireOption(const QCommandLineParser& parser, const char* name) {
    if (!parser.isSet(QString::fromLatin1(name)))
        throw CliError(std::string("missing --") + name);
}

} // namespace

int runExciteCommand(const QStringList& arguments) {
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Print the excitation of METHOD.md section 9 (random levels joined by ramps, channels "
        "shifted by T/3) as CSV: t,u1,...,um at full precision."));
    const ValueOptions add{parser};
    add("inputs", "Number of input channels m.", "M");
    add("lo", "Lowest level (e.g. 51.2 duty counts).", "A");
    add("hi", "Highest level (e.g. 153.6 or 102.4).", "B");
    add("transition", "Transition time T between levels, seconds.", "T");
    add("ts", "Sample period, seconds.", "TS");
    add("samples", "Number of samples K (t = 0, TS, ..., (K-1)·TS).", "K");
    add("seed", "Seed of the levels (default 0).", "S");
    addJsonOption(parser);
    parseOrThrow(parser, arguments, 0, 0);
    for (const char* name : {"inputs", "lo", "hi", "transition", "ts", "samples"})
        requireOption(parser, name);

    const double big = std::numeric_limits<double>::max();
    const int m = intOption(parser, QStringLiteral("inputs"), 1, 1, 1000);
    const double lo = doubleOption(parser, QStringLiteral("lo"), 0.0, -big, big);
    const double hi = doubleOption(parser, QStringLiteral("hi"), 0.0, -big, big);
    const double transition = doubleOption(parser, QStringLiteral("transition"), 0.0,
                                           std::numeric_limits<double>::min(), big);
    const double ts =
        doubleOption(parser, QStringLiteral("ts"), 0.0, std::numeric_limits<double>::min(), big);
    const int samples = intOption(parser, QStringLiteral("samples"), 0, 1, 100'000'000);
    const int seed = intOption(parser, QStringLiteral("seed"), 0, 0, INT_MAX);
    if (lo > hi)
        throw CliError("--lo " + QString::number(lo, 'g', 17).toStdString() + " is above --hi " +
                       QString::number(hi, 'g', 17).toStdString());

    koopman::Matrix u;
    try {
        const koopman::Excitation excitation(m, lo, hi, transition,
                                             static_cast<std::uint64_t>(seed));
        u = excitation.sample(samples, ts);
    } catch (const koopman::InputError& e) {
        throw CliError(e.what());
    }

    if (parser.isSet(QStringLiteral("json"))) {
        nlohmann::json t = nlohmann::json::array(), rows = nlohmann::json::array();
        for (koopman::Index k = 0; k < u.rows(); ++k) {
            t.push_back(static_cast<double>(k) * ts);
            nlohmann::json row = nlohmann::json::array();
            for (koopman::Index c = 0; c < u.cols(); ++c)
                row.push_back(u(k, c));
            rows.push_back(row);
        }
        printJson({{"excitation",
                    {{"inputs", m},
                     {"lo", lo},
                     {"hi", hi},
                     {"transition", transition},
                     {"ts", ts},
                     {"samples", samples},
                     {"seed", seed}}},
                   {"t", t},
                   {"u", rows}});
        return 0;
    }
    std::printf("t");
    for (int c = 1; c <= m; ++c)
        std::printf(",u%d", c);
    std::printf("\n");
    for (koopman::Index k = 0; k < u.rows(); ++k) {
        // The same t the generator used (k·Ts), printed so that it reads back bit for bit.
        std::printf("%.17g", static_cast<double>(k) * ts);
        for (koopman::Index c = 0; c < u.cols(); ++c)
            std::printf(",%.17g", u(k, c));
        std::printf("\n");
    }
    return 0;
}

} // namespace kwcli
