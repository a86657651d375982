// koopman-cli reference: a REF.csv for `control` made to fit a saved model — steps, a sine, a
// circle or a figure-eight inside the range its training data covered (the model's saved
// scaling), warning on stderr where a chosen centre or amplitude leaves it. The generator is
// core's (koopman::generateReference); this file reads the options and writes the file.
#include "cli/CliSupport.h"
#include "cli/Commands.h"

#include "koopman/Error.h"
#include "koopman/control/ReferenceGenerator.h"

#include <QCommandLineParser>

#include <climits>
#include <cmath>
#include <cstdio>

namespace kwcli {

namespace {

void addReferenceOptions(QCommandLineParser& p) {
    addModelCommandArguments(
        p, QStringLiteral("reference"),
        QStringLiteral(
            "Writes a reference trajectory (REF.csv for `koopman-cli control`) for a saved\n"
            "model: one row per sample at its Ts, the first value held for the settle time.\n"
            "Shapes: steps (levels spread over the range), sine (outputs a turn apart),\n"
            "circle and figure8 (two outputs, --plane). By default each output moves about\n"
            "the centre of the range its training data covered, by --fraction of its half\n"
            "range; a --center or --amplitude that leaves the range is warned about and\n"
            "clipped to it (--allow-outside keeps it as asked)."));
    const ValueOptions add{p};
    add("shape", "steps, sine, circle or figure8.", "SHAPE");
    add("out", "The REF.csv to write.", "REF.csv");
    add("duration", "Length after the settle time, s (default 60).", "SEC");
    add("settle", "The first value is held this long, s (default 10, control's --settle).", "SEC");
    add("period", "One lap of sine, circle or figure8, s (default 20).", "SEC");
    add("hold", "Time on each step level, s (default 12).", "SEC");
    add("fraction", "Default amplitude: this fraction of each output's half range (default 0.5).",
        "F");
    add("center", "Centre per output, comma-separated, the outputs' units.", "C1,C2,...");
    add("amplitude", "Amplitude per output, comma-separated, the outputs' units.", "A1,A2,...");
    add("plane", "circle/figure8: the two outputs, by name (default the first two).", "X,Y");
    add("seed", "Which step levels (default 0).", "S");
    p.addOption({QStringLiteral("allow-outside"),
                 QStringLiteral("Keep values outside the training range (still warned).")});
    addJsonOption(p);
    addPluginDirOption(p);
}

int outputIndex(const koopman::ChannelList& outputs, const QString& name) {
    for (std::size_t j = 0; j < outputs.size(); ++j)
        if (outputs[j].name == name.toStdString())
            return static_cast<int>(j);
    std::string known;
    for (const auto& c : outputs)
        known += (known.empty() ? "" : ", ") + c.name;
    throw CliError("--plane: the model has no output '" + name.toStdString() + "' (" + known +
                   ")");
}

} // namespace

int runReferenceCommand(const QStringList& arguments) {
    QCommandLineParser parser;
    addReferenceOptions(parser);
    parseOrThrow(parser, arguments, 1, 1);
    for (const char* name : {"shape", "out"})
        if (!parser.isSet(QString::fromLatin1(name)))
            throw CliError(std::string("missing --") + name);
    const auto registry = makeRegistry(parser);
    const QString modelPath = parser.positionalArguments().at(1);
    const koopman::SavedModel saved = loadModelArgument(modelPath, *registry);

    koopman::ReferenceRequest request;
    try {
        request.shape =
            koopman::referenceShapeFromString(parser.value(QStringLiteral("shape")).toStdString());
    } catch (const koopman::InputError& e) {
        throw CliError(std::string("--shape: ") + e.what());
    }
    if (!(saved.samplePeriod > 0.0))
        throw CliError(modelPath.toStdString() +
                       ": the model does not say its sample period (saved before "
                       "\"sample_period\" was written): fit it again");
    request.ts = saved.samplePeriod;
    request.duration = doubleOption(parser, QStringLiteral("duration"), 60.0, 1e-9, 1e7);
    request.settle = doubleOption(parser, QStringLiteral("settle"), 10.0, 0.0, 1e7);
    request.period = doubleOption(parser, QStringLiteral("period"), 20.0, 1e-9, 1e7);
    request.hold = doubleOption(parser, QStringLiteral("hold"), 12.0, 1e-9, 1e7);
    request.fraction = doubleOption(parser, QStringLiteral("fraction"), 0.5, 1e-9, 1e3);
    request.center = numberListOption(parser, QStringLiteral("center"));
    request.amplitude = numberListOption(parser, QStringLiteral("amplitude"));
    request.seed =
        static_cast<std::uint64_t>(intOption(parser, QStringLiteral("seed"), 0, 0, INT_MAX));
    request.clip = !parser.isSet(QStringLiteral("allow-outside"));
    if (parser.isSet(QStringLiteral("plane"))) {
        const QStringList plane = listOption(parser, QStringLiteral("plane"));
        if (plane.size() != 2)
            throw CliError("--plane: two output names, X,Y");
        request.planeX = outputIndex(saved.outputs, plane[0]);
        request.planeY = outputIndex(saved.outputs, plane[1]);
    }

    koopman::GeneratedReference generated;
    const std::string out = parser.value(QStringLiteral("out")).toStdString();
    try {
        generated = koopman::generateReference(request, saved.outputs, saved.scaling.outputs());
        koopman::writeReferenceCsv(out, generated.reference, saved.outputs, request.ts);
    } catch (const koopman::InputError& e) {
        throw CliError(e.what());
    }
    for (const std::string& w : generated.warnings)
        printError(QStringLiteral("koopman-cli reference: warning: ") + QString::fromStdString(w));
    if (parser.isSet(QStringLiteral("json"))) {
        printJson({{"file", out},
                   {"samples", generated.reference.samples()},
                   {"sample_period", request.ts},
                   {"warnings", generated.warnings}});
    } else {
        std::printf("%lld samples at Ts = %g s -> %s\n",
                    static_cast<long long>(generated.reference.samples()), request.ts,
                    out.c_str());
    }
    return 0;
}

} // namespace kwcli
