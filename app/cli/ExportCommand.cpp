// koopman-cli export: a saved model for MATLAB (.mat) and NumPy (.npz), docs/export.md.
#include "cli/CliSupport.h"
#include "cli/Commands.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"
#include "koopman/evaluation/SavedModel.h"
#include "koopman/export/ModelExport.h"

#include <QCommandLineParser>

#include <cstdio>
#include <string>

namespace kwcli {

namespace {

void addExportOptions(QCommandLineParser& p) {
    addModelCommandArguments(p, QStringLiteral("export"), QStringLiteral(
        "Writes a saved model (MODEL.json from fit --save) for other tools: its matrices,\n"
        "scaling, basis description, plugin ids and parameters (layout: docs/export.md)."));
    p.addOption({QStringLiteral("mat"),
                 QStringLiteral("Write a MATLAB v5 .mat file: one struct 'sysid' (params, "
                                "plugins, scaling, channels, model, basis, nrmse, meta)."),
                 QStringLiteral("FILE.mat")});
    p.addOption({QStringLiteral("npz"),
                 QStringLiteral("Write a NumPy .npz file: one .npy array per variable, "
                                "named <group>_<name> (model_A, scaling_output_center, ...)."),
                 QStringLiteral("FILE.npz")});
    addJsonOption(p);
    addPluginDirOption(p);
}

} // namespace

int runExportCommand(const QStringList& arguments) {
    QCommandLineParser parser;
    addExportOptions(parser);
    parseOrThrow(parser, arguments, 1, 1);
    const bool mat = parser.isSet(QStringLiteral("mat"));
    const bool npz = parser.isSet(QStringLiteral("npz"));
    if (!mat && !npz)
        throw CliError("give --mat FILE.mat and/or --npz FILE.npz (see --help)");
    const std::string modelFile = parser.positionalArguments().at(1).toStdString();
    const std::string place = koopman::printable(modelFile);
    const auto registry = makeRegistry(parser);

    // The model is rebuilt through its plugins first, so that a broken file is refused with
    // the loader's message rather than exported half-read.
    nlohmann::json saved;
    (void)loadModelArgument(parser.positionalArguments().at(1), *registry, &saved);
    koopman::ModelArrays arrays;
    try {
        arrays = koopman::modelArraysOf(saved);
    } catch (const koopman::InputError& e) {
        throw CliError(place + ": " + koopman::printable(e.what()));
    } catch (const nlohmann::json::exception& e) {
        throw CliError(place + ": saved model is malformed (" + koopman::printable(e.what()) + ")");
    }

    nlohmann::json written = nlohmann::json::object();
    try {
        if (mat) {
            const std::string file = parser.value(QStringLiteral("mat")).toStdString();
            koopman::writeMatFile(arrays, file);
            written["mat"] = file;
        }
        if (npz) {
            const std::string file = parser.value(QStringLiteral("npz")).toStdString();
            koopman::writeNpzFile(arrays, file);
            written["npz"] = file;
        }
    } catch (const koopman::InputError& e) {
        throw CliError(e.what());
    }
    if (parser.isSet(QStringLiteral("json"))) {
        written["model"] = modelFile;
        written["arrays"] = arrays.arrays.size();
        printJson(written);
    } else {
        for (const auto& [kind, file] : written.items())
            std::printf("%s: %s (%zu arrays)\n", kind.c_str(), file.get<std::string>().c_str(),
                        arrays.arrays.size());
    }
    return 0;
}

} // namespace kwcli
