#pragma once
/// @file StateSpaceModelPlugin.h
/// @brief The state-space baseline as a Qt model plugin: the Qt-free StateSpaceModelFactory
/// implementing the plugin interface.
#include "koopman/models/StateSpaceModelFactory.h"
#include "koopman/plugin/ModelPlugin.h"

namespace koopman {

using StateSpaceModelPlugin = StateSpaceModelFactory<ModelPlugin>;

} // namespace koopman
