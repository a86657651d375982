#pragma once
/// @file ClosedLoop.h
/// @brief Koopman MPC closing the loop around a virtual rig in lock-step (as fast as it
/// computes, not in real time), the run recorded into a session the way the recorder writes
/// one (koopman::RecordingStore), and scored as METHOD.md §10 says.
#include "koopman/control/ControlLoop.h"
#include "koopman/control/KoopmanMpc.h"
#include "koopman/control/Reference.h"
#include "koopman/evaluation/SavedModel.h"
#include "koopman/rigs/Rig.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace koopman {

/// @brief The controller's choices in the user's terms (scalars times METHOD.md's I).
struct ControlWeights {
    int horizon = 10;
    double q = 1.0;
    double r = 0.01;
    double s = 1.0;
    /// Unset: QuickQP for a KLM, ALGLIB's dense interior point for a KBM, whose QPs are
    /// formed again every sample and which QuickQP solved slowly (0.6 s) on the 3D arm
    /// (docs/control.md).
    std::optional<QpAlgorithm> algorithm;
    /// Optional output bounds in the outputs' units, one per output (+infinity / −infinity:
    /// none on that side); both empty: none. Soft (MpcSettings::yMin).
    std::vector<double> outputMin;
    std::vector<double> outputMax;
};

/// MPC settings for `saved` on `rig`: its weights, and the rig's input range (each `in`
/// channel's MIN … MAX) in the model's scaled units; the time budget is the model's sample
/// period (the rig's when the model has none); the output bounds scaled as the model's
/// outputs. Throws InputError naming the first channel whose name differs between the model
/// and the rig, when their sample periods differ, or for output bounds of the wrong count or
/// with min above max (naming the output).
[[nodiscard]] MpcSettings mpcSettingsFor(const SavedModel& saved, const Rig& rig,
                                         const ControlWeights& weights);
/// The same for a rig known by its channel table (a rig on a serial port: its handshake), named
/// `rigName` in messages, sampling every `rigTs` s.
[[nodiscard]] MpcSettings mpcSettingsFor(const SavedModel& saved, const std::string& rigName,
                                         double rigTs, const std::vector<RigChannel>& inputs,
                                         const std::vector<RigChannel>& outputs,
                                         const ControlWeights& weights);

/// @brief One closed-loop run to make.
struct ControlRunPlan {
    std::filesystem::path session; ///< created from the rig when it has no session.json
    std::string run;
    Index samples = 0;      ///< 0: as many as the reference has
    double settle = 10.0;   ///< s: tracking is scored from t ≥ settle
    std::uint64_t seed = 0; ///< of the rig's sensor noise
    /// What the run's `recording.control` entry says besides the weights and the results
    /// (the model's and the reference's files).
    nlohmann::json details = nlohmann::json::object();
};

/// The aux channels of a control session: the rig's pressures, then `ref_<output>` per
/// output (the reference recorded beside what it asked for).
[[nodiscard]] ChannelList controlAuxChannels(const Rig& rig);

/// Resets the rig to `plan.seed` and runs it for plan.samples (the reference's length when 0)
/// samples. For k < d the rig rests at its lowest duties (there is no ζ_k yet); from k = d on,
/// every sample relifts from the measured outputs and applied inputs, plans over the reference
/// preview and applies the first input. Each sample is recorded (inputs applied, outputs
/// measured, aux = pressures and the reference r_k); the rig is vented at the end and on every
/// error. Throws InputError for a session that can not take the run (RecordingStore's
/// messages) or a bad plan.
[[nodiscard]] ControlOutcome runClosedLoop(Rig& rig, const SavedModel& saved, KoopmanMpc& mpc,
                                           const Reference& reference, const ControlRunPlan& plan);

} // namespace koopman
