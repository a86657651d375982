#include "koopman/analysis/StateMatrices.h"

#include "koopman/models/KoopmanNonlinearModel.h"
#include "koopman/models/LiftedKoopmanModel.h"
#include "koopman/models/StateSpaceModel.h"

namespace koopman {

StateMatrices stateMatricesOf(const Model& model) {
    StateMatrices out;
    if (const auto* lifted = dynamic_cast<const LiftedKoopmanModel*>(&model)) {
        if (!lifted->fitted()) {
            out.reason = "the model is not fitted";
            return out;
        }
        out.hasStateMatrix = true;
        out.A = lifted->a();
        out.B = lifted->b();
        out.C = lifted->c();
        out.D = Matrix::Zero(out.C.rows(), out.B.cols());
        out.isLinear = lifted->h().empty();
        if (out.isLinear) {
            out.source = "lifted A of the KLM";
            if (lifted->config().rollout == Rollout::Relifted)
                out.reason = "the model free-runs relifted (psi re-applied every step): the "
                             "frequency response is that of its lifted linear system";
        } else {
            out.source = "lifted A of the KBM at u = 0";
            out.reason = "the KBM is bilinear (its response depends on the input level): no "
                         "frequency response";
        }
        return out;
    }
    if (const auto* ssm = dynamic_cast<const StateSpaceModel*>(&model)) {
        if (!ssm->fitted()) {
            out.reason = "the model is not fitted";
            return out;
        }
        const LtiSystem& sys = ssm->system();
        out.hasStateMatrix = true;
        out.isLinear = true;
        out.source = "A of the state-space model";
        out.A = sys.A;
        out.B = sys.B;
        out.C = sys.C;
        out.D = sys.D;
        return out;
    }
    if (dynamic_cast<const KoopmanNonlinearModel*>(&model)) {
        // Said as a sentence of its own: the CLI and the GUI put it after their own words.
        out.reason = "the KNM re-lifts W psi([zeta; u]) every step, a nonlinear map with no "
                     "state matrix (no eigenvalues, no frequency response)";
        return out;
    }
    out.reason = "no state matrix is known for model '" + model.id() + "'";
    return out;
}

} // namespace koopman
