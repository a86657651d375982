#pragma once
/// @file BasisPluginAdapter.h
/// @brief A built-in basis family as a Qt basis plugin: the Qt-free FamilyBasisFactory
/// implementing the plugin interface. A plugin is this plus its QObject and metadata.
#include "koopman/lifting/FamilyBasisFactory.h"
#include "koopman/plugin/BasisPlugin.h"

namespace koopman {

template <class Family, bool LinearTerms>
using BasisPluginAdapter = FamilyBasisFactory<Family, LinearTerms, BasisPlugin>;

} // namespace koopman
