#pragma once
/// @file SavedModel.h
/// @brief Reading a saved model (CONTRACT.md MODEL.json) back: the envelope written by
/// savedModelJson (FitRunner.h) around the model's own JSON, rebuilt through its plugins.
#include "koopman/data/Channel.h"
#include "koopman/evaluation/FitRunner.h"
#include "koopman/models/Model.h"
#include "koopman/prep/Scaling.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>

namespace koopman {

/// The `format` and newest `version` of MODEL.json this build writes and reads.
inline constexpr const char* kSavedModelFormat = "koopman-model";
inline constexpr int kSavedModelVersion = 1;

/// @brief A fitted model ready to predict: the model, the scaling it was fitted with, and
/// the channels it expects (by name, in order).
struct SavedModel {
    std::shared_ptr<Model> model;
    Scaling scaling;
    ChannelList inputs;
    ChannelList outputs;
    std::string modelId;
    std::string basisId;             ///< empty for models without a basis (ssm)
    /// The config it was fitted with (the envelope's "config", ModelConfig::fromJson; the
    /// model's own config when a file has none).
    ModelConfig config;
    nlohmann::json nrmse;            ///< {"train", "test"} as scored when it was saved
    double samplePeriod = 0.0;       ///< "sample_period": Ts of its session in s (0: not saved)
};

/// Rebuilds a saved model. Throws InputError naming the field for a wrong format, a version
/// this build does not read, a missing or malformed field, or a plugin that is not loaded.
[[nodiscard]] SavedModel loadSavedModel(const nlohmann::json& saved, const PluginLookup& plugins);

/// Reads and rebuilds MODEL.json; errors name the file. With `document`, also hands back the
/// JSON as read (the exporters write its arrays once the model has been seen to rebuild).
[[nodiscard]] SavedModel loadSavedModelFile(const std::filesystem::path& file,
                                            const PluginLookup& plugins,
                                            nlohmann::json* document = nullptr);

/// Checks that a session has the channels a saved model was fitted on (same names, same
/// order); throws InputError naming the first channel that differs.
void checkChannels(const SavedModel& saved, const Session& session);

} // namespace koopman
