#include "koopman/evaluation/Improvement.h"

#include "koopman/evaluation/FitRunner.h"

namespace koopman {

std::optional<double> improvementOverSsm(const std::optional<double>& ssm,
                                         const std::optional<double>& nrmse) {
    if (!ssm || !nrmse || !(*ssm > 0.0)) // !(> 0) also rejects NaN
        return std::nullopt;
    return (*ssm - *nrmse) / *ssm;
}

Improvement improvementOverSsm(const FitOutcome& ssm, const FitOutcome& fit) {
    return {improvementOverSsm(ssm.train.nrmse, fit.train.nrmse),
            improvementOverSsm(ssm.test.nrmse, fit.test.nrmse)};
}

} // namespace koopman
