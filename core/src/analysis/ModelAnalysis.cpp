#include "koopman/analysis/ModelAnalysis.h"

#include "koopman/Error.h"
#include "koopman/analysis/StateMatrices.h"

#include <algorithm>
#include <cmath>

namespace koopman {

std::string ModelAnalysis::frequencyUnit() const {
    return hasSamplePeriod ? "Hz" : "cycles/sample";
}

std::string ModelAnalysis::timeUnit() const {
    return hasSamplePeriod ? "s" : "samples";
}

double sessionSamplePeriod(const Session& session) {
    if (session.samplePeriod > 0.0)
        return session.samplePeriod;
    for (const Run& run : session.runs) {
        if (run.t.size() < 2)
            continue;
        std::vector<double> steps(static_cast<std::size_t>(run.t.size() - 1));
        for (Index k = 0; k + 1 < run.t.size(); ++k)
            steps[std::size_t(k)] = run.t(k + 1) - run.t(k);
        std::nth_element(steps.begin(), steps.begin() + long(steps.size() / 2), steps.end());
        const double median = steps[steps.size() / 2];
        if (median > 0.0 && std::isfinite(median))
            return median;
    }
    return 0.0;
}

namespace {

void checkSessionChannels(const AnalysisSubject& subject) {
    const Session& s = *subject.session;
    auto compare = [](const ChannelList& expected, const ChannelList& actual, const char* kind) {
        if (expected.size() != actual.size())
            throw InputError(std::string("the model was fitted on ") +
                             std::to_string(expected.size()) + " " + kind +
                             " channel(s) but the session has " + std::to_string(actual.size()));
        for (std::size_t i = 0; i < expected.size(); ++i)
            if (expected[i].name != actual[i].name)
                throw InputError(std::string(kind) + " channel " + std::to_string(i + 1) +
                                 ": the model expects '" + expected[i].name +
                                 "' but the session has '" + actual[i].name + "'");
    };
    compare(subject.inputs, s.inputs, "input");
    compare(subject.outputs, s.outputs, "output");
}

void analyzeStateMatrix(const AnalysisSubject& subject, const AnalysisRequest& request,
                        ModelAnalysis& out) {
    const StateMatrices sm = stateMatricesOf(*subject.model);
    out.hasStateMatrix = sm.hasStateMatrix;
    out.stateMatrixSource = sm.source;
    out.note = sm.reason;
    if (!sm.hasStateMatrix)
        return;
    out.order = sm.A.rows();
    const auto eigenvalues = eigenvaluesByModulus(sm.A);
    for (const auto& l : eigenvalues)
        out.modes.push_back(modeOf(l, out.samplePeriod));
    out.spectralRadius = spectralRadius(eigenvalues);
    out.modesOutside = modesOutsideUnitCircle(eigenvalues);
    if (!sm.isLinear)
        return;
    const std::vector<double> grid =
        request.frequencies.empty() ? defaultFrequencyGrid(out.samplePeriod) : request.frequencies;
    out.frequencyResponse = inPhysicalUnits(
        frequencyResponse(sm.A, sm.B, sm.C, sm.D, grid, out.samplePeriod), *subject.scaling);
}

void analyzeOnSession(const AnalysisSubject& subject, const AnalysisRequest& request,
                      CancelFlag cancel, ModelAnalysis& out) {
    checkSessionChannels(subject);
    std::vector<Part> parts = partsOf(*subject.session, PartRole::Test);
    out.partsRole = "test";
    if (parts.empty()) {
        parts = partsOf(*subject.session, PartRole::Train);
        out.partsRole = "train";
    }
    if (parts.empty())
        throw InputError("the session has no parts to analyse the model on");
    for (Part& p : parts)
        p = subject.scaling->scalePart(p);
    out.horizon = horizonCurve(*subject.model, parts, request.horizon, cancel);
    if (cancel && cancel->load())
        throw CancelledError("cancelled");
    out.residuals = residualCorrelations(*subject.model, parts, request.maxLag);
}

nlohmann::json optionalNumber(const std::optional<double>& v) {
    return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json finiteOrNull(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json channelNames(const ChannelList& channels) {
    nlohmann::json a = nlohmann::json::array();
    for (const Channel& c : channels)
        a.push_back({{"name", c.name}, {"unit", c.unit}});
    return a;
}

nlohmann::json frequencyResponseJson(const FrequencyResponse& fr) {
    nlohmann::json magnitude = nlohmann::json::array(), magnitudeDbJ = nlohmann::json::array(),
                   phase = nlohmann::json::array(), re = nlohmann::json::array(),
                   im = nlohmann::json::array();
    for (const auto& perInput : fr.gain) {
        nlohmann::json mo = nlohmann::json::array(), dbo = nlohmann::json::array(),
                       po = nlohmann::json::array(), reo = nlohmann::json::array(),
                       imo = nlohmann::json::array();
        for (const auto& g : perInput) {
            nlohmann::json mi = nlohmann::json::array(), dbi = nlohmann::json::array(),
                           pi = nlohmann::json::array(), rei = nlohmann::json::array(),
                           imi = nlohmann::json::array();
            for (const auto& v : g) {
                mi.push_back(finiteOrNull(std::abs(v)));
                dbi.push_back(finiteOrNull(magnitudeDb(v)));
                pi.push_back(finiteOrNull(phaseDegrees(v)));
                rei.push_back(finiteOrNull(v.real()));
                imi.push_back(finiteOrNull(v.imag()));
            }
            mo.push_back(std::move(mi));
            dbo.push_back(std::move(dbi));
            po.push_back(std::move(pi));
            reo.push_back(std::move(rei));
            imo.push_back(std::move(imi));
        }
        magnitude.push_back(std::move(mo));
        magnitudeDbJ.push_back(std::move(dbo));
        phase.push_back(std::move(po));
        re.push_back(std::move(reo));
        im.push_back(std::move(imo));
    }
    return {{"frequency_hz", fr.frequencies},
            {"magnitude", magnitude},
            {"magnitude_db", magnitudeDbJ},
            {"phase_deg", phase},
            {"real", re},
            {"imag", im}};
}

} // namespace

ModelAnalysis analyzeModel(const AnalysisSubject& subject, const AnalysisRequest& request,
                           CancelFlag cancel) {
    if (!subject.model || !subject.scaling)
        throw InputError("analysis: no fitted model to analyse");
    ModelAnalysis out;
    out.modelId = subject.model->id();
    out.inputs = subject.inputs;
    out.outputs = subject.outputs;
    out.hasSamplePeriod = subject.samplePeriod > 0.0;
    out.samplePeriod = out.hasSamplePeriod ? subject.samplePeriod : 1.0;
    out.samplePeriodSource = out.hasSamplePeriod ? subject.samplePeriodSource : "none";
    if (request.horizon < 1)
        throw InputError("horizon: expected an integer >= 1, got " +
                         std::to_string(request.horizon));
    analyzeStateMatrix(subject, request, out);
    if (subject.session)
        analyzeOnSession(subject, request, cancel, out);
    return out;
}

nlohmann::json toJson(const ModelAnalysis& a) {
    nlohmann::json j;
    j["model_id"] = a.modelId;
    j["inputs"] = channelNames(a.inputs);
    j["outputs"] = channelNames(a.outputs);
    j["sample_time"] = a.hasSamplePeriod ? nlohmann::json(a.samplePeriod) : nlohmann::json(nullptr);
    j["sample_time_source"] = a.samplePeriodSource;
    j["frequency_unit"] = a.frequencyUnit();
    j["time_unit"] = a.timeUnit();
    j["state_matrix"] =
        a.hasStateMatrix ? nlohmann::json(a.stateMatrixSource) : nlohmann::json(nullptr);
    j["order"] = a.hasStateMatrix ? nlohmann::json(a.order) : nlohmann::json(nullptr);
    if (!a.note.empty())
        j["note"] = a.note;
    nlohmann::json eig = nlohmann::json::array(), modes = nlohmann::json::array();
    for (const Mode& m : a.modes) {
        eig.push_back({m.lambda.real(), m.lambda.imag()});
        modes.push_back({{"re", m.lambda.real()},
                         {"im", m.lambda.imag()},
                         {"magnitude", m.magnitude},
                         {"natural_frequency", optionalNumber(m.naturalFrequency)},
                         {"frequency", optionalNumber(m.frequency)},
                         {"damping_ratio", optionalNumber(m.dampingRatio)},
                         {"time_constant", optionalNumber(m.timeConstant)}});
    }
    j["eigenvalues"] = a.hasStateMatrix ? eig : nlohmann::json(nullptr);
    j["modes"] = a.hasStateMatrix ? modes : nlohmann::json(nullptr);
    j["spectral_radius"] =
        a.hasStateMatrix ? nlohmann::json(a.spectralRadius) : nlohmann::json(nullptr);
    j["modes_outside_unit_circle"] =
        a.hasStateMatrix ? nlohmann::json(a.modesOutside) : nlohmann::json(nullptr);
    j["frequency_response"] =
        a.frequencyResponse ? frequencyResponseJson(*a.frequencyResponse) : nlohmann::json(nullptr);
    if (a.horizon) {
        nlohmann::json status = nlohmann::json::array(), nrmse = nlohmann::json::array(),
                       per = nlohmann::json::array();
        for (std::size_t h = 0; h < a.horizon->horizons.size(); ++h) {
            status.push_back(toString(a.horizon->status[h]));
            nrmse.push_back(optionalNumber(a.horizon->nrmse[h]));
            nlohmann::json po = nlohmann::json::array();
            for (const auto& v : a.horizon->perOutput[h])
                po.push_back(optionalNumber(v));
            per.push_back(std::move(po));
        }
        j["horizon"] = {{"parts", a.partsRole},
                        {"h", a.horizon->horizons},
                        {"status", status},
                        {"nrmse", nrmse},
                        {"nrmse_per_output", per}};
    } else {
        j["horizon"] = nullptr;
    }
    if (a.residuals) {
        const ResidualCorrelations& r = *a.residuals;
        std::vector<int> lags(std::size_t(r.maxLag) + 1);
        for (std::size_t l = 0; l < lags.size(); ++l)
            lags[l] = int(l);
        j["residuals"] = {{"parts", a.partsRole},
                          {"samples", r.samples},
                          {"lags", lags},
                          {"band", r.band},
                          {"confidence", 0.99},
                          {"autocorrelation", r.autocorrelation},
                          {"cross_correlation", r.crossCorrelation},
                          {"skipped_parts", r.skippedParts}};
    } else {
        j["residuals"] = nullptr;
    }
    return j;
}

} // namespace koopman
