// koopman-cli analyze: modes, frequency response, and with a session the error-versus-horizon
// curve and the residual correlations of a saved model (docs/analysis.md).
#include "cli/CliSupport.h"
#include "cli/Commands.h"

#include "koopman/Error.h"
#include "koopman/analysis/ModelAnalysis.h"
#include "koopman/evaluation/SavedModel.h"

#include <QCommandLineParser>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>

namespace kwcli {

namespace {

void addAnalyzeOptions(QCommandLineParser& parser) {
    addModelCommandArguments(parser, QStringLiteral("analyze"), QStringLiteral(
        "Eigenvalues and modes of a saved model's state matrix, the frequency response of a "
        "linear model (KLM, SSM) in the session's units, and with --session the h-step NRMSE "
        "for h = 1..H and the residual correlations of the one-step predictions "
        "(docs/analysis.md)."));
    parser.addOption({QStringLiteral("session"),
                      QStringLiteral("Session for the horizon curve and the residuals (its test "
                                     "parts, else its training parts); also gives Ts."),
                      QStringLiteral("S")});
    parser.addOption({QStringLiteral("freq-range"),
                      QStringLiteral("Frequency grid LO:HI:N in Hz (log-spaced; default N = 200 "
                                     "from Nyquist/1000 to Nyquist)."),
                      QStringLiteral("LO:HI:N")});
    parser.addOption({QStringLiteral("horizon"),
                      QStringLiteral("Largest horizon H of the error-versus-horizon curve "
                                     "(default 50)."),
                      QStringLiteral("H")});
    addJsonOption(parser);
    addCsvColumnOptions(parser);
    addPluginDirOption(parser);
}

std::vector<double> frequencyGridOption(const QCommandLineParser& parser) {
    if (!parser.isSet(QStringLiteral("freq-range")))
        return {};
    const QString text = parser.value(QStringLiteral("freq-range"));
    const QStringList fields = text.split(QLatin1Char(':'));
    bool okLo = false, okHi = false, okN = false;
    const double lo = fields.value(0).toDouble(&okLo);
    const double hi = fields.value(1).toDouble(&okHi);
    const int n = fields.value(2).toInt(&okN);
    if (fields.size() != 3 || !okLo || !okHi || !okN)
        throw CliError("--freq-range: expected LO:HI:N (e.g. 0.01:50:200), got '" +
                       text.toStdString() + "'");
    try {
        return koopman::logFrequencyGrid(lo, hi, n);
    } catch (const koopman::InputError& e) {
        // The core says "frequency range: …"; the user typed --freq-range.
        std::string why = e.what();
        const std::string prefix = "frequency range: ";
        if (why.rfind(prefix, 0) == 0)
            why = why.substr(prefix.size());
        throw CliError("--freq-range: " + why);
    }
}

std::string cell(const std::optional<double>& v, const char* format = "%10.4g") {
    char text[40];
    if (!v || !std::isfinite(*v))
        return "         -";
    std::snprintf(text, sizeof text, format, *v);
    return text;
}

std::string unitOf(const koopman::Channel& c) {
    return c.unit.empty() || c.unit == "-" ? std::string("1") : c.unit;
}

void printModes(const koopman::ModelAnalysis& a) {
    if (!a.hasStateMatrix) {
        // The note says why there is none ("… with no state matrix …"), as a sentence.
        std::string why = a.note.empty() ? std::string("no state matrix") : a.note;
        why[0] = char(std::toupper(static_cast<unsigned char>(why[0])));
        std::printf("%s\n", why.c_str());
        return;
    }
    std::printf("State matrix: %s, order %lld; spectral radius %.6g, %d mode(s) outside the unit "
                "circle\n",
                a.stateMatrixSource.c_str(), static_cast<long long>(a.order), a.spectralRadius,
                a.modesOutside);
    if (!a.note.empty())
        std::printf("Note: %s\n", a.note.c_str());
    const std::string f = a.frequencyUnit(), t = a.timeUnit();
    std::printf("\n%4s %12s %12s %10s %12s %12s %10s %12s\n", "#", "re", "im", "|lambda|",
                ("f_n (" + f + ")").c_str(), ("f (" + f + ")").c_str(), "damping",
                ("tau (" + t + ")").c_str());
    for (std::size_t i = 0; i < a.modes.size(); ++i) {
        const koopman::Mode& m = a.modes[i];
        std::printf("%4zu %12.6g %12.6g %10.6g %12s %12s %10s %12s%s\n", i + 1, m.lambda.real(),
                    m.lambda.imag(), m.magnitude, cell(m.naturalFrequency, "%12.5g").c_str(),
                    cell(m.frequency, "%12.5g").c_str(), cell(m.dampingRatio, "%10.4f").c_str(),
                    cell(m.timeConstant, "%12.5g").c_str(),
                    m.magnitude > 1.0 + 1e-9 ? "  outside" : "");
    }
}

void printFrequencyResponse(const koopman::ModelAnalysis& a) {
    if (!a.frequencyResponse) {
        if (a.hasStateMatrix)
            std::printf("\nNo frequency response: %s\n", a.note.c_str());
        return;
    }
    const koopman::FrequencyResponse& fr = *a.frequencyResponse;
    const std::size_t count = fr.frequencies.size();
    const std::size_t step = std::max<std::size_t>(1, (count + 9) / 10);
    std::printf("\nFrequency response, gain in output unit per input unit (%zu points from %g to "
                "%g %s; every %zu%s shown, all in --json):\n",
                count, fr.frequencies.front(), fr.frequencies.back(), a.frequencyUnit().c_str(),
                step, step == 1 ? "" : "th");
    for (std::size_t j = 0; j < a.outputs.size(); ++j)
        for (std::size_t i = 0; i < a.inputs.size(); ++i) {
            std::printf("\n  %s -> %s (%s / %s)\n  %12s %12s %12s %10s\n", a.inputs[i].name.c_str(),
                        a.outputs[j].name.c_str(), unitOf(a.outputs[j]).c_str(),
                        unitOf(a.inputs[i]).c_str(), ("f (" + a.frequencyUnit() + ")").c_str(),
                        "|G|", "|G| (dB)", "phase (deg)");
            const auto& g = fr.gain[j][i];
            for (std::size_t f = 0; f < count; f += step) {
                std::printf("  %12.5g %12.5g %12.4f %10.2f\n", fr.frequencies[f], std::abs(g[f]),
                            koopman::magnitudeDb(g[f]), koopman::phaseDegrees(g[f]));
                if (f + step >= count && f + 1 != count)
                    f = count - 1 - step; // always end on the last point (Nyquist)
            }
        }
}

void printSessionDiagnostics(const koopman::ModelAnalysis& a) {
    if (!a.horizon)
        return;
    const koopman::HorizonCurve& h = *a.horizon;
    std::printf("\nError versus horizon on the %s parts (h-step NRMSE):\n  %6s %12s\n",
                a.partsRole.c_str(), "h", "NRMSE");
    const int last = h.horizons.back();
    for (std::size_t k = 0; k < h.horizons.size(); ++k) {
        const int hk = h.horizons[k];
        if (hk <= 5 || hk % 10 == 0 || hk == last)
            std::printf("  %6d %12s\n", hk,
                        h.nrmse[k] ? cell(h.nrmse[k], "%12.5g").c_str()
                                   : koopman::toString(h.status[k]));
    }
    const koopman::ResidualCorrelations& r = *a.residuals;
    std::printf("\nResiduals of the one-step predictions: %lld samples, lags 0..%d, 99%% band "
                "+-%.4g\n",
                static_cast<long long>(r.samples), r.maxLag, r.band);
    if (r.skippedParts > 0)
        std::printf("  (%d part(s) skipped: their one-step prediction diverged)\n", r.skippedParts);
    for (std::size_t j = 0; j < a.outputs.size(); ++j) {
        const auto& ac = r.autocorrelation[j];
        double worst = 0.0;
        for (std::size_t l = 1; l < ac.size(); ++l)
            worst = std::max(worst, std::abs(ac[l]));
        std::printf("  %s: autocorrelation %d of %d lags (1..%d) outside the band, max |r| %.4f\n",
                    a.outputs[j].name.c_str(), r.autocorrelationOutside(j), r.maxLag, r.maxLag,
                    worst);
        for (std::size_t i = 0; i < a.inputs.size(); ++i) {
            const auto& cc = r.crossCorrelation[j][i];
            double w = 0.0;
            for (double v : cc)
                w = std::max(w, std::abs(v));
            std::printf("    with %s: cross-correlation %d of %d lags (0..%d) outside the band, "
                        "max |r| %.4f\n",
                        a.inputs[i].name.c_str(), r.crossCorrelationOutside(j, i), r.maxLag + 1,
                        r.maxLag, w);
        }
    }
}

} // namespace

int runAnalyzeCommand(const QStringList& arguments) {
    QCommandLineParser parser;
    addAnalyzeOptions(parser);
    parseOrThrow(parser, arguments, 1, 1);
    const QString modelPath = parser.positionalArguments().at(1);
    koopman::AnalysisRequest request;
    request.frequencies = frequencyGridOption(parser);
    request.horizon = intOption(parser, QStringLiteral("horizon"), 50, 1, 100000);
    const auto registry = makeRegistry(parser);

    koopman::SavedModel saved = loadModelArgument(modelPath, *registry);
    koopman::AnalysisSubject subject;
    subject.model = saved.model.get();
    subject.scaling = &saved.scaling;
    subject.inputs = saved.inputs;
    subject.outputs = saved.outputs;
    if (saved.samplePeriod > 0.0) {
        subject.samplePeriod = saved.samplePeriod;
        subject.samplePeriodSource = "model";
    }
    std::optional<koopman::Session> session;
    const QString sessionPath = parser.value(QStringLiteral("session"));
    if (parser.isSet(QStringLiteral("session"))) {
        session = loadSessionArgument(sessionPath, parser);
        if (const double ts = koopman::sessionSamplePeriod(*session); ts > 0.0) {
            subject.samplePeriod = ts;
            subject.samplePeriodSource = "session";
        }
        subject.session = &*session;
    }
    if (!request.frequencies.empty() && subject.samplePeriod > 0.0 &&
        request.frequencies.back() > 0.5 / subject.samplePeriod * (1.0 + 1e-12))
        throw CliError("--freq-range: HI = " + std::to_string(request.frequencies.back()) +
                       " Hz is above the Nyquist frequency " +
                       std::to_string(0.5 / subject.samplePeriod) + " Hz");

    koopman::ModelAnalysis analysis;
    try {
        analysis = koopman::analyzeModel(subject, request);
    } catch (const koopman::InputError& e) {
        throw CliError((session ? sessionPath.toStdString() + ": " : std::string()) + e.what());
    }

    if (parser.isSet(QStringLiteral("json"))) {
        nlohmann::json j = koopman::toJson(analysis);
        j["model"] = modelPath.toStdString();
        if (!saved.basisId.empty())
            j["basis"] = saved.basisId;
        j["session"] = session ? nlohmann::json(session->name) : nlohmann::json(nullptr);
        printJson(j);
        return 0;
    }
    std::printf("%s: %s%s\n", modelPath.toLocal8Bit().constData(), saved.modelId.c_str(),
                saved.basisId.empty() ? "" : (" / " + saved.basisId).c_str());
    if (analysis.hasSamplePeriod)
        std::printf("Sample time %g s (from the %s)\n", analysis.samplePeriod,
                    analysis.samplePeriodSource.c_str());
    else
        std::printf("The model carries no sample time (give --session): frequencies in "
                    "cycles/sample, times in samples\n");
    printModes(analysis);
    printFrequencyResponse(analysis);
    printSessionDiagnostics(analysis);
    return 0;
}

} // namespace kwcli
