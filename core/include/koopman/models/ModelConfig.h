#pragma once
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace koopman {

/// How KLM and KBM evolve in a free run (METHOD.md §7).
enum class Rollout { Lifted, Relifted };

[[nodiscard]] const char* toString(Rollout r);
/// Throws InputError naming the parameter for anything but "lifted" / "relifted".
[[nodiscard]] Rollout rolloutFromString(const std::string& s);

/// @brief Everything that selects one fit (docs/parameters.md).
///
/// The fields every fit has (delays, ridge, rollout, seed) are typed members; what one plugin
/// alone understands lives in its own namespace: `modelParams` for the model plugin (the
/// SSM's "order"), `basisParams` for the basis plugin ("degree", the Gaussian "sigma"). The
/// seed is a member, not a Gaussian parameter: it is the seed of every random draw of the fit
/// (today only the Gaussian centers), so a sweep or a workspace keeps one seed whatever basis
/// it runs, and the basis receives it through basisArguments().
///
/// toJson/fromJson are the one serialized form, used by saved models, `fit` and sweep
/// results, reports and workspaces.
struct ModelConfig {
    std::string model = "linear";                          ///< model plugin id
    nlohmann::json modelParams = nlohmann::json::object(); ///< {"order", …}
    std::string basis;                                     ///< basis plugin id ("" for ssm)
    nlohmann::json basisParams = nlohmann::json::object(); ///< {"degree", "sigma", …}
    int delays = 1;                                        ///< d
    double ridge = 0.0;                                    ///< λ
    Rollout rollout = Rollout::Lifted;
    std::uint64_t seed = 0; ///< of mt19937_64 for the Gaussian centers (METHOD.md §4)
    /// Sizes of the data, not choices: filled from the session by runFit (m and n).
    int inputs = 0;
    int outputs = 0;

    /// ρ, basisParams["degree"] (1 when unset).
    [[nodiscard]] int degree() const;
    /// What the basis plugin is built with: basisParams plus the fit's "seed".
    [[nodiscard]] nlohmann::json basisArguments() const;

    /// {"model", "basis", "delays", "ridge", "rollout", "seed", "degree", "basis_params",
    /// "model_params"}; "basis", "degree" and "basis_params" only for a model with a basis.
    /// `inputs`/`outputs` are not part of it (saved models add them).
    [[nodiscard]] nlohmann::json toJson() const;
    /// The inverse of toJson; also reads what earlier builds wrote (a top-level "order",
    /// "seed" inside "basis_params"). Absent fields keep their defaults; unknown ones are
    /// ignored (the object may be a whole saved model or a `fit` result). Throws InputError
    /// "<where>: field 'ridge' …" for a field of the wrong type or out of range.
    [[nodiscard]] static ModelConfig fromJson(const nlohmann::json& j,
                                              const std::string& where = "model config");

    friend bool operator==(const ModelConfig& a, const ModelConfig& b);
    friend bool operator!=(const ModelConfig& a, const ModelConfig& b) { return !(a == b); }
};

/// @brief Sizes of a fit, known before anything is built (CONTRACT.md, the `fit` JSON).
struct ModelDimensions {
    int variables = 0;                       ///< p of the basis (q or q + m)
    std::optional<std::uint64_t> basisDim;   ///< N_h (null for ssm)
    std::optional<std::uint64_t> liftedDim;  ///< N (null for ssm)
    std::uint64_t regressorDim = 0;          ///< columns of the regressor
    std::uint64_t targetDim = 0;             ///< columns of the fitted target (rows not set exactly)
    std::optional<int> order;                ///< n_x for ssm (after the fit when automatic)
};

/// @brief What a fit will cost, estimated from the dimensions (the memory and time guard).
struct ResourceEstimate {
    double bytes = 0.0;  ///< peak memory of the fit and its evaluation
    double flops = 0.0;  ///< floating-point operations of the fit and its evaluation
    std::string breakdown; ///< human-readable: which matrix needs what
};

} // namespace koopman
