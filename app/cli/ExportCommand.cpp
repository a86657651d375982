// koopman-cli export: a saved model for MATLAB (.mat), NumPy (.npz) and a microcontroller
// (a freestanding C99 header), docs/export.md.
#include "cli/CliSupport.h"
#include "cli/Commands.h"

#include "koopman/BuildInfo.h"
#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"
#include "koopman/evaluation/SavedModel.h"
#include "koopman/export/CHeaderExport.h"
#include "koopman/export/ModelExport.h"

#include <QCommandLineParser>

#include <cstdio>
#include <filesystem>
#include <string>

namespace kwcli {

namespace {

void addExportOptions(QCommandLineParser& p) {
    addModelCommandArguments(
        p, QStringLiteral("export"),
        QStringLiteral(
            "Writes a saved model (MODEL.json from fit --save) for other tools: its matrices,\n"
            "scaling, basis description, plugin ids and parameters (layout: docs/export.md),\n"
            "or a C99 header that predicts with it on a microcontroller."));
    p.addOption({QStringLiteral("mat"),
                 QStringLiteral("Write a MATLAB v5 .mat file: one struct 'sysid' (params, "
                                "plugins, scaling, channels, model, basis, nrmse, meta)."),
                 QStringLiteral("FILE.mat")});
    p.addOption({QStringLiteral("npz"),
                 QStringLiteral("Write a NumPy .npz file: one .npy array per variable, "
                                "named <group>_<name> (model_A, scaling_output_center, ...)."),
                 QStringLiteral("FILE.npz")});
    p.addOption({QStringLiteral("c-header"),
                 QStringLiteral("Write a freestanding C99 header (float or double, no allocation): "
                                "the scaling, lifting and matrices and <name>_init/<name>_step, "
                                "<name> from the file name. KLM, KBM and KNM models."),
                 QStringLiteral("FILE.h")});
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
    const bool header = parser.isSet(QStringLiteral("c-header"));
    if (!mat && !npz && !header)
        throw CliError("give --mat FILE.mat, --npz FILE.npz and/or --c-header FILE.h (see --help)");
    const std::string modelFile = parser.positionalArguments().at(1).toStdString();
    const std::string place = koopman::printable(modelFile);
    const auto registry = makeRegistry(parser);

    // The model is rebuilt through its plugins first, so that a broken file is refused with
    // the loader's message rather than exported half-read.
    nlohmann::json saved;
    const koopman::SavedModel loaded =
        loadModelArgument(parser.positionalArguments().at(1), *registry, &saved);
    koopman::ModelArrays arrays;
    std::string headerText;
    try {
        if (mat || npz)
            arrays = koopman::modelArraysOf(saved);
        if (header) {
            // The header is generated from the rebuilt model's own description (its basis's
            // terms in this build's order), and before anything is written: a model the
            // header cannot hold leaves no file behind, not even the .mat or .npz.
            nlohmann::json rebuilt = saved;
            rebuilt["model"] = loaded.model->toJson();
            koopman::CHeaderOptions options;
            const std::filesystem::path file =
                parser.value(QStringLiteral("c-header")).toStdString();
            options.prefix = koopman::cIdentifier(file.stem().string());
            options.workbenchVersion = KW_VERSION;
            options.source = std::filesystem::path(modelFile).filename().string();
            headerText = koopman::cHeaderText(rebuilt, options);
        }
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
        if (header) {
            const std::string file = parser.value(QStringLiteral("c-header")).toStdString();
            koopman::writeCHeaderFile(headerText, file);
            written["c_header"] = file;
        }
    } catch (const koopman::InputError& e) {
        throw CliError(e.what());
    }
    if (parser.isSet(QStringLiteral("json"))) {
        written["model"] = modelFile;
        if (mat || npz)
            written["arrays"] = arrays.arrays.size();
        printJson(written);
    } else {
        for (const auto& [kind, file] : written.items()) {
            if (kind == "c_header")
                std::printf("c-header: %s (%zu bytes)\n", file.get<std::string>().c_str(),
                            headerText.size());
            else
                std::printf("%s: %s (%zu arrays)\n", kind.c_str(), file.get<std::string>().c_str(),
                            arrays.arrays.size());
        }
    }
    return 0;
}

} // namespace kwcli
