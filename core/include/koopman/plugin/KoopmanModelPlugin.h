#pragma once
/// @file KoopmanModelPlugin.h
/// @brief The linear, bilinear and nonlinear Koopman models as a Qt model plugin: the Qt-free
/// KoopmanModelFactory implementing the plugin interface, so that each plugin is only its
/// QObject factory and its metadata.
#include "koopman/models/KoopmanModelFactory.h"
#include "koopman/plugin/ModelPlugin.h"

namespace koopman {

using KoopmanModelPlugin = KoopmanModelFactory<ModelPlugin>;

} // namespace koopman
