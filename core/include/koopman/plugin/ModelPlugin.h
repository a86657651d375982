#pragma once
/// @file ModelPlugin.h
/// @brief The Qt plugin interface of a model plugin (a thin QObject factory): a ModelFactory
/// with an IID. Part of koopman_plugin; the engine takes the plain ModelFactory.
#include "koopman/models/ModelFactory.h"

#include <QtPlugin>

namespace koopman {

class ModelPlugin : public ModelFactory {};

} // namespace koopman

#define KOOPMAN_MODEL_PLUGIN_IID "org.koopman-workbench.ModelPlugin/1.0"
Q_DECLARE_INTERFACE(koopman::ModelPlugin, KOOPMAN_MODEL_PLUGIN_IID)
