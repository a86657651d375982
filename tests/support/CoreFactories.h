#pragma once
/// @file CoreFactories.h
/// @brief A PluginLookup over the core's own factories — the five basis families
/// (CoreBases.h) and the linear, bilinear, nonlinear and ssm models — the same classes the
/// plugins instantiate, over the Qt-free interfaces. For suites (and the core-only check)
/// that run the engine without loading plugins. Links koopman_evaluation.
#include "CoreBases.h"

#include "koopman/evaluation/FitRunner.h"
#include "koopman/models/KoopmanModelFactory.h"
#include "koopman/models/StateSpaceModelFactory.h"

#include <map>
#include <string>
#include <vector>

namespace kwtest {

/// The model factory of `id` ("linear", "bilinear", "nonlinear", "ssm"), or null.
inline const koopman::ModelFactory* coreModel(const std::string& id) {
    using namespace koopman;
    static const KoopmanModelFactory<> linear(KoopmanKind::Linear);
    static const KoopmanModelFactory<> bilinear(KoopmanKind::Bilinear);
    static const KoopmanModelFactory<> nonlinear(KoopmanKind::Nonlinear);
    static const StateSpaceModelFactory<> ssm;
    static const std::map<std::string, const ModelFactory*> byId{
        {"linear", &linear}, {"bilinear", &bilinear}, {"nonlinear", &nonlinear}, {"ssm", &ssm}};
    const auto it = byId.find(id);
    return it == byId.end() ? nullptr : it->second;
}

/// runFit / runSweep / loadSavedModel over the core's factories.
inline koopman::PluginLookup coreLookup() {
    koopman::PluginLookup l;
    l.basis = [](const std::string& id) { return core_bases::find(id); };
    l.model = [](const std::string& id) { return coreModel(id); };
    l.ids = [](const std::string& kind) {
        return kind == "basis" ? core_bases::ids()
                               : std::vector<std::string>{"bilinear", "linear", "nonlinear", "ssm"};
    };
    return l;
}

} // namespace kwtest
