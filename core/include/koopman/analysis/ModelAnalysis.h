#pragma once
/// @file ModelAnalysis.h
/// @brief The whole analysis of one fitted model (`koopman-cli analyze`, the GUI's Analysis
/// tab, the report's pole and Bode figures): modes of the state matrix, the frequency
/// response in the session's units, and with a session the error-versus-horizon curve and the
/// residual correlations. The JSON layout is docs/analysis.md.
#include "koopman/analysis/FrequencyResponse.h"
#include "koopman/analysis/Modes.h"
#include "koopman/analysis/PredictionDiagnostics.h"
#include "koopman/data/Channel.h"
#include "koopman/data/Session.h"
#include "koopman/models/Model.h"
#include "koopman/prep/Scaling.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace koopman {

struct AnalysisRequest {
    /// The frequency grid (the CLI's frequency range); empty: defaultFrequencyGrid of the sample
    /// time.
    std::vector<double> frequencies;
    int horizon = 50; ///< H of the error-versus-horizon curve
    int maxLag = 25;  ///< residual correlations for lags 0 … maxLag
};

/// @brief What is analysed: a fitted model with the scaling and channels it was fitted on.
struct AnalysisSubject {
    const Model* model = nullptr;
    const Scaling* scaling = nullptr;
    ChannelList inputs;
    ChannelList outputs;
    /// Ts in s; 0 when unknown (the analysis then works per sample).
    double samplePeriod = 0.0;
    std::string samplePeriodSource; ///< "session", "model" or "" (unknown)
    /// The session for the horizon curve and the residuals (its test parts, else its
    /// training parts); null: neither is computed.
    const Session* session = nullptr;
};

struct ModelAnalysis {
    std::string modelId;
    ChannelList inputs;
    ChannelList outputs;
    double samplePeriod = 1.0; ///< the Ts used (1 when unknown: per-sample units)
    bool hasSamplePeriod = false;
    std::string samplePeriodSource; ///< "session", "model" or "none"
    bool hasStateMatrix = false;
    std::string stateMatrixSource;
    std::string note; ///< why no state matrix / no frequency response, or a caveat
    Index order = 0;
    std::vector<Mode> modes; ///< by decreasing |λ|
    double spectralRadius = 0.0;
    int modesOutside = 0;
    std::optional<FrequencyResponse> frequencyResponse; ///< physical units; linear models only
    std::string partsRole; ///< "test" or "train": the parts of the session used
    std::optional<HorizonCurve> horizon;
    std::optional<ResidualCorrelations> residuals;

    /// "Hz" or "cycles/sample", "s" or "samples".
    [[nodiscard]] std::string frequencyUnit() const;
    [[nodiscard]] std::string timeUnit() const;
};

/// The sample time of a session: its nominal Ts, else the median step of its first run's
/// time column; 0 when neither gives one.
[[nodiscard]] double sessionSamplePeriod(const Session& session);

/// Runs the analysis. Throws InputError for a bad request (grid, horizon) or a session whose
/// channels the model was not fitted on, CancelledError when `cancel` is raised.
[[nodiscard]] ModelAnalysis analyzeModel(const AnalysisSubject& subject,
                                         const AnalysisRequest& request,
                                         CancelFlag cancel = nullptr);

/// docs/analysis.md's layout (CONTRACT.md: "eigenvalues" [[re, im], …] by decreasing modulus,
/// "spectral_radius", "frequency_response" {frequency_hz, magnitude, phase_deg} [out][in][f]).
[[nodiscard]] nlohmann::json toJson(const ModelAnalysis& analysis);

} // namespace koopman
