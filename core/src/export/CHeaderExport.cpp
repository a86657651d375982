#include "koopman/export/CHeaderExport.h"

#include "CHeaderLifting.h"
#include "CHeaderText.h"
#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"
#include "koopman/data/SessionIo.h"

#include <cctype>
#include <cstdio>
#include <sstream>
#include <vector>

namespace koopman {

namespace {

using cheader::bad;
using cheader::refuse;
using nlohmann::json;

/// A matrix of MODEL.json ({rows, cols, data row-major}), checked for shape and finiteness.
struct Dense {
    int rows = 0;
    int cols = 0;
    std::vector<double> data;
};

Dense denseOf(const json& j, const std::string& field, int rows, int cols) {
    if (!j.is_object() || !j.contains("rows") || !j.contains("cols") || !j.contains("data") ||
        !j["rows"].is_number_integer() || !j["cols"].is_number_integer() || !j["data"].is_array())
        bad(field, "is not a matrix {rows, cols, data}");
    Dense m;
    m.rows = j["rows"].get<int>();
    m.cols = j["cols"].get<int>();
    if (m.rows != rows || m.cols != cols)
        bad(field, "is " + std::to_string(m.rows) + " x " + std::to_string(m.cols) + ", expected " +
                       std::to_string(rows) + " x " + std::to_string(cols));
    if (j["data"].size() != std::size_t(rows) * std::size_t(cols))
        bad(field, "has " + std::to_string(j["data"].size()) + " numbers for " +
                       std::to_string(rows) + " x " + std::to_string(cols));
    for (const json& x : j["data"]) {
        if (!x.is_number())
            bad(field, "holds a value that is not a number");
        m.data.push_back(x.get<double>());
    }
    return m;
}

/// The first `rows` rows of a matrix (the relifted rollout needs only the output rows).
Dense topRows(const Dense& m, int rows) {
    Dense top{rows, m.cols, {}};
    top.data.assign(m.data.begin(), m.data.begin() + std::ptrdiff_t(rows) * m.cols);
    return top;
}

int intAt(const json& parent, const char* key, const std::string& where, int min) {
    if (!parent.is_object() || !parent.contains(key) || !parent[key].is_number_integer())
        bad(where + key, "is missing or not an integer");
    const long long v = parent[key].get<long long>();
    if (v < min || v > 1000000)
        bad(where + key, "is out of range (" + std::to_string(v) + ")");
    return int(v);
}

struct ScaledChannel {
    std::string name, unit;
    double center = 0.0, half = 1.0;
};

std::vector<ScaledChannel> channelsOf(const json& saved, const char* names, const char* scales,
                                      int count) {
    const json& list = saved.contains(names) ? saved[names] : json();
    const json& scaling = saved.contains("scaling") ? saved["scaling"] : json();
    const json& s = scaling.is_object() && scaling.contains(scales) ? scaling[scales] : json();
    if (!list.is_array() || int(list.size()) != count)
        bad(names, "must list " + std::to_string(count) + " channels");
    if (!s.is_array() || int(s.size()) != count)
        bad(std::string("scaling.") + scales, "must list " + std::to_string(count) + " channels");
    std::vector<ScaledChannel> out;
    for (int i = 0; i < count; ++i) {
        const json& c = list[std::size_t(i)];
        const json& e = s[std::size_t(i)];
        const std::string at = std::string("scaling.") + scales + "[" + std::to_string(i) + "]";
        if (!e.is_object() || !e.contains("center") || !e.contains("half") ||
            !e["center"].is_number() || !e["half"].is_number() || !(e["half"].get<double>() > 0))
            bad(at, "needs a number 'center' and a positive 'half'");
        ScaledChannel ch;
        ch.name = c.is_object() && c.contains("name") && c["name"].is_string()
                      ? c["name"].get<std::string>()
                      : "?";
        ch.unit = c.is_object() && c.contains("unit") && c["unit"].is_string()
                      ? c["unit"].get<std::string>()
                      : "";
        ch.center = e["center"].get<double>();
        ch.half = e["half"].get<double>();
        out.push_back(std::move(ch));
    }
    return out;
}

std::string channelText(const std::vector<ScaledChannel>& channels) {
    std::string text;
    for (const ScaledChannel& c : channels)
        text += (text.empty() ? "" : ", ") + c.name + (c.unit.empty() ? "" : " [" + c.unit + "]");
    return text;
}

enum class Kind { Linear, Bilinear, Nonlinear };

void emitState(cheader::Text& t, bool lifted, bool nonlinear, int tableSize) {
    t.code(R"(/* The model's state between samples: everything lives here, nothing is allocated. */
typedef struct {
    KW_REAL zeta[@U@_ZETA_DIM]; /* scaled zeta_k: y_k .. y_{k-d}, u_{k-1} .. u_{k-d} */
)");
    if (lifted)
        t.code(R"(    KW_REAL z[@U@_LIFTED_DIM]; /* the lifted state z_k (lifted rollout) */
    KW_REAL next[@U@_LIFTED_DIM];
)");
    else
        t.code("    KW_REAL psi[@U@_LIFTED_DIM]; /* psi of the current variables */\n");
    if (nonlinear)
        t.code("    KW_REAL v[@U@_VARIABLES]; /* [zeta_k; u_k] */\n");
    if (tableSize > 0)
        t.code("    KW_REAL table[@U@_TABLE]; /* the basis's per-variable functions */\n");
    t.code("} @P@_state;\n\n");
}

// The delay embedding's shift (DelayEmbedding::shift): zeta_{k+1} = [y_{k+1}; y_k .. y_{k+1-d};
// u_k; u_{k-1} .. u_{k+1-d}], the ring of past values moved down one block.
void emitHelpers(cheader::Text& t, int d) {
    t.code(R"(static inline void @P@_scale_inputs(const KW_REAL* u, KW_REAL* scaled) {
    int i;
    for (i = 0; i < @U@_INPUTS; ++i)
        scaled[i] = (u[i] - @U@_INPUT_CENTER[i]) / @U@_INPUT_HALF[i];
}

/* 1 when every scaled output is finite and within 1e6 (METHOD.md section 7) */
static inline int @P@_bounded(const KW_REAL* y) {
    int i;
    for (i = 0; i < @U@_OUTPUTS; ++i)
        if (!(y[i] <= KW_LITERAL(1e6) && y[i] >= -KW_LITERAL(1e6)))
            return 0;
    return 1;
}

static inline void @P@_unscale_outputs(const KW_REAL* scaled, KW_REAL* y) {
    int i;
    for (i = 0; i < @U@_OUTPUTS; ++i)
        y[i] = scaled[i] * @U@_OUTPUT_HALF[i] + @U@_OUTPUT_CENTER[i];
}

)");
    t.code(R"(static inline void @P@_shift(KW_REAL* zeta, const KW_REAL* y, const KW_REAL* u) {
    int k;
    for (k = @U@_OUTPUTS * @U@_DELAYS - 1; k >= 0; k--)
        zeta[@U@_OUTPUTS + k] = zeta[k];
    for (k = 0; k < @U@_OUTPUTS; ++k)
        zeta[k] = y[k];
)");
    if (d == 0)
        t.code("    (void)u;\n");
    else
        t.code(R"(    for (k = @U@_INPUTS * (@U@_DELAYS - 1) - 1; k >= 0; k--)
        zeta[@U@_OUTPUTS * (@U@_DELAYS + 1) + @U@_INPUTS + k] =
            zeta[@U@_OUTPUTS * (@U@_DELAYS + 1) + k];
    for (k = 0; k < @U@_INPUTS; ++k)
        zeta[@U@_OUTPUTS * (@U@_DELAYS + 1) + k] = u[k];
)");
    t.code("}\n\n");
}

void emitInit(cheader::Text& t, int d, bool lifted) {
    t.code(
        R"(/* Starts a free run at sample k from the measured y_k .. y_{k-d} and u_{k-1} .. u_{k-d}
   (physical units, newest first): zeta_k, and for the lifted rollout z_k = psi(zeta_k). */
static inline void @P@_init(@P@_state* s, const KW_REAL* y_recent, const KW_REAL* u_recent) {
    int j, c;
    for (j = 0; j <= @U@_DELAYS; ++j)
        for (c = 0; c < @U@_OUTPUTS; ++c)
            s->zeta[j * @U@_OUTPUTS + c] =
                (y_recent[j * @U@_OUTPUTS + c] - @U@_OUTPUT_CENTER[c]) / @U@_OUTPUT_HALF[c];
)");
    if (d == 0)
        t.code("    (void)u_recent;\n");
    else
        t.code(R"(    for (j = 0; j < @U@_DELAYS; ++j)
        for (c = 0; c < @U@_INPUTS; ++c)
            s->zeta[@U@_OUTPUTS * (@U@_DELAYS + 1) + j * @U@_INPUTS + c] =
                (u_recent[j * @U@_INPUTS + c] - @U@_INPUT_CENTER[c]) / @U@_INPUT_HALF[c];
)");
    if (lifted)
        t.code("    @P@_lift(s, s->zeta, s->z);\n");
    t.code("}\n\n");
}

// One row r of A x + B u (+ sum_i u_i H_i x) in the order the core adds them
// (LiftedStepper / ReliftedStepper: A x, then B u, then each H_i x times u_i).
constexpr const char* kRow = R"(            KW_REAL acc = KW_LITERAL(0.0), bu = KW_LITERAL(0.0);
            for (c = 0; c < @U@_LIFTED_DIM; ++c)
                acc += @U@_A[r][c] * x[c];
            for (i = 0; i < @U@_INPUTS; ++i)
                bu += @U@_B[r][i] * us[i];
            acc += bu;
)";
constexpr const char* kBilinearRow = R"(            for (i = 0; i < @U@_INPUTS; ++i) {
                KW_REAL hx = KW_LITERAL(0.0);
                for (c = 0; c < @U@_LIFTED_DIM; ++c)
                    hx += @U@_H[i][r][c] * x[c];
                acc += hx * us[i];
            }
)";

void emitStep(cheader::Text& t, bool bilinear, bool nonlinear, bool lifted) {
    t.code(
        R"(/* One sample: u_k (physical units) in, the predicted y_{k+1} out. 0: ok, 1: diverged. */
static inline int @P@_step(@P@_state* s, const KW_REAL* u, KW_REAL* y_next) {
    KW_REAL us[@U@_INPUTS];
    int r, c;
)");
    if (!nonlinear)
        t.code("    int i;\n");
    t.code("    @P@_scale_inputs(u, us);\n");
    if (nonlinear) {
        t.code(R"(    {
        KW_REAL y[@U@_OUTPUTS];
        for (c = 0; c < @U@_ZETA_DIM; ++c)
            s->v[c] = s->zeta[c];
        for (c = 0; c < @U@_INPUTS; ++c)
            s->v[@U@_ZETA_DIM + c] = us[c];
        @P@_lift(s, s->v, s->psi);
        for (r = 0; r < @U@_OUTPUTS; ++r) {
            KW_REAL acc = KW_LITERAL(0.0);
            for (c = 0; c < @U@_LIFTED_DIM; ++c)
                acc += @U@_W[r][c] * s->psi[c];
            y[r] = acc;
        }
        @P@_shift(s->zeta, y, us);
        @P@_unscale_outputs(y, y_next);
        return @P@_bounded(y) ? 0 : 1;
    }
}
)");
        return;
    }
    if (lifted) {
        t.code(R"(    {
        const KW_REAL* x = s->z;
        int finite = 1;
        for (r = 0; r < @U@_LIFTED_DIM; ++r) {
)");
        t.code(kRow);
        if (bilinear)
            t.code(kBilinearRow);
        t.code(R"(            s->next[r] = acc;
        }
        for (r = 0; r < @U@_LIFTED_DIM; ++r) {
            s->z[r] = s->next[r];
            if (!(s->z[r] - s->z[r] == KW_LITERAL(0.0)))
                finite = 0;
        }
        @P@_unscale_outputs(s->z, y_next);
        return finite && @P@_bounded(s->z) ? 0 : 1;
    }
}
)");
        return;
    }
    t.code(R"(    {
        const KW_REAL* x = s->psi;
        KW_REAL y[@U@_OUTPUTS];
        @P@_lift(s, s->zeta, s->psi);
        for (r = 0; r < @U@_OUTPUTS; ++r) {
)");
    t.code(kRow);
    if (bilinear)
        t.code(kBilinearRow);
    t.code(R"(            y[r] = acc;
        }
        @P@_shift(s->zeta, y, us);
        @P@_unscale_outputs(y, y_next);
        return @P@_bounded(y) ? 0 : 1;
    }
}
)");
}

} // namespace

std::string cIdentifier(const std::string& text) {
    std::string id;
    for (const char c : text) {
        if (id.size() >= 40)
            break;
        const auto u = static_cast<unsigned char>(c);
        id += std::isalnum(u) && u < 128 ? char(std::tolower(u)) : '_';
    }
    if (id.empty())
        return "kw_model";
    if (!std::isalpha(static_cast<unsigned char>(id[0])))
        id = "kw_" + id;
    return id;
}

std::string cHeaderText(const json& saved, const CHeaderOptions& options) {
    if (!saved.is_object() || !saved.contains("model") || !saved["model"].is_object())
        bad("model", "is missing or not an object");
    const json& model = saved["model"];
    const std::string id = model.contains("model") && model["model"].is_string()
                               ? model["model"].get<std::string>()
                               : std::string();
    if (model.contains("route") && model["route"] == "kernel")
        refuse("model '" + id +
               "' was fitted on the kernel route (docs/kernel-route.md): it "
               "predicts from its training points and weights, it has no feature matrices");
    if (id == "ssm")
        refuse("the state-space baseline's free run starts from an initial state fitted by "
               "least squares over each part's first samples, which a step function cannot do");
    Kind kind{};
    if (id == "linear")
        kind = Kind::Linear;
    else if (id == "bilinear")
        kind = Kind::Bilinear;
    else if (id == "nonlinear")
        kind = Kind::Nonlinear;
    else
        refuse("model '" + id + "' is not one of linear, bilinear, nonlinear");

    const json& params = model.contains("parameters") ? model["parameters"] : json();
    const int n = intAt(params, "outputs", "model.parameters.", 1);
    const int m = intAt(params, "inputs", "model.parameters.", 0);
    const int d = intAt(params, "delays", "model.parameters.", 0);
    if (m == 0)
        refuse("the model has no inputs (a step function is driven by them)");
    const std::string rollout =
        params.is_object() && params.contains("rollout") && params["rollout"].is_string()
            ? params["rollout"].get<std::string>()
            : "lifted";
    if (rollout != "lifted" && rollout != "relifted")
        bad("model.parameters.rollout", "is '" + rollout + "', expected lifted or relifted");
    const bool lifted = kind != Kind::Nonlinear && rollout == "lifted";
    const int q = n * (d + 1) + m * d;
    const int p = kind == Kind::Nonlinear ? q + m : q;
    if (!model.contains("basis"))
        bad("model.basis", "is missing");
    const cheader::Lifting lifting(model["basis"], p);
    const int bigN = lifting.dimension();
    if (model.contains("lifted_dim") && model["lifted_dim"] != bigN)
        bad("model.lifted_dim",
            "is " + model["lifted_dim"].dump() + ", the basis gives " + std::to_string(bigN));
    const std::vector<ScaledChannel> ins = channelsOf(saved, "inputs", "inputs", m);
    const std::vector<ScaledChannel> outs = channelsOf(saved, "outputs", "outputs", n);

    const std::string P = cIdentifier(options.prefix.empty() ? "kw_model" : options.prefix);
    cheader::Text t(P);
    std::ostringstream about;
    const std::string kindName = kind == Kind::Linear     ? "linear (KLM)"
                                 : kind == Kind::Bilinear ? "bilinear (KBM)"
                                                          : "nonlinear (KNM)";
    about << "model:    " << kindName << (kind == Kind::Nonlinear ? "" : ", rollout " + rollout)
          << "\n"
          << "basis:    " << lifting.description() << "\n"
          << "delays:   d = " << d << " (zeta has q = " << q
          << " entries), basis variables p = " << p << "\n"
          << "lifted:   N = " << bigN << "\n"
          << "inputs:   " << channelText(ins) << "\n"
          << "outputs:  " << channelText(outs) << "\n";
    if (saved.contains("sample_period") && saved["sample_period"].is_number())
        about << "sample period: " << saved["sample_period"].get<double>() << " s\n";
    about << "fitted by Koopman Workbench "
          << (saved.contains("workbench") && saved["workbench"].is_string()
                  ? saved["workbench"].get<std::string>()
                  : std::string("unknown"))
          << (options.source.empty() ? "" : ", saved as " + options.source) << "\n"
          << "generated by Koopman Workbench "
          << (options.workbenchVersion.empty() ? "unknown" : options.workbenchVersion)
          << " (its C header export); do not edit, export again instead.";
    t.opening(about.str());

    t.define("OUTPUTS", n, "n, outputs");
    t.define("INPUTS", m, "m, inputs");
    t.define("DELAYS", d, "d, delays");
    t.define("ZETA_DIM", q, "q = n(d+1) + m d, the delay-embedded state");
    t.define("VARIABLES", p, "p, the basis variables");
    t.define("LIFTED_DIM", bigN, "N, the lifted dimension (METHOD.md section 5)");
    t.blank();

    std::vector<double> v;
    for (const ScaledChannel& c : ins)
        v.push_back(c.center);
    t.vector("INPUT_CENTER", v, "u' = (u - center) / half (METHOD.md section 2)");
    v.clear();
    for (const ScaledChannel& c : ins)
        v.push_back(c.half);
    t.vector("INPUT_HALF", v, "");
    v.clear();
    for (const ScaledChannel& c : outs)
        v.push_back(c.center);
    t.vector("OUTPUT_CENTER", v, "y = y' half + center");
    v.clear();
    for (const ScaledChannel& c : outs)
        v.push_back(c.half);
    t.vector("OUTPUT_HALF", v, "");

    const int matrixRows = lifted ? bigN : n; // a re-lifting step needs only the output rows
    if (kind == Kind::Nonlinear) {
        const Dense w = denseOf(model.contains("W") ? model["W"] : json(), "model.W", n, bigN);
        t.matrix("W", w.rows, w.cols, w.data, "y_{k+1} = W psi([zeta_k; u_k])");
    } else {
        const Dense a = denseOf(model.contains("A") ? model["A"] : json(), "model.A", bigN, bigN);
        const Dense b = denseOf(model.contains("B") ? model["B"] : json(), "model.B", bigN, m);
        const Dense ra = topRows(a, matrixRows), rb = topRows(b, matrixRows);
        t.matrix("A", ra.rows, ra.cols, ra.data,
                 lifted ? "z_{k+1} = A z_k + B u_k (+ sum_i u_{k,i} H_i z_k)"
                        : "the output rows of A, B (and H_i): y_{k+1} = C (A psi(zeta_k) + ...)");
        t.matrix("B", rb.rows, rb.cols, rb.data, "");
        if (kind == Kind::Bilinear) {
            const json& h = model.contains("H") ? model["H"] : json();
            if (!h.is_array() || int(h.size()) != m)
                bad("model.H", "must be a list of " + std::to_string(m) + " matrices");
            std::vector<double> stack;
            for (int i = 0; i < m; ++i) {
                const Dense hi = topRows(
                    denseOf(h[std::size_t(i)], "model.H[" + std::to_string(i) + "]", bigN, bigN),
                    matrixRows);
                stack.insert(stack.end(), hi.data.begin(), hi.data.end());
            }
            t.stack("H", m, matrixRows, bigN, stack, "the bilinear blocks H_i");
        }
    }
    t.blank();
    lifting.emitConstants(t);
    emitState(t, lifted, kind == Kind::Nonlinear, lifting.tableSize());
    lifting.emitLift(t);
    emitHelpers(t, d);
    emitInit(t, d, lifted);
    emitStep(t, kind == Kind::Bilinear, kind == Kind::Nonlinear, lifted);
    t.closing();
    return t.str();
}

void writeCHeaderFile(const std::string& text, const std::filesystem::path& file) {
    try {
        writeFileAtomically(file, text);
    } catch (const std::exception& e) {
        throw InputError(printable(file.string()) + ": cannot write the C header (" +
                         printable(e.what()) + ")");
    }
}

} // namespace koopman
