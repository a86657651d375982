#pragma once
/// @file BasisPlugin.h
/// @brief The Qt plugin interface of a basis plugin (a thin QObject factory, Qt's Plug & Paint
/// pattern): a BasisFactory with an IID, so that QPluginLoader can vet and qobject_cast it.
/// Part of koopman_plugin, the one library of the core that sees Qt; the engine itself takes
/// the plain BasisFactory the registry hands out.
#include "koopman/lifting/BasisFactory.h"

#include <QtPlugin>

namespace koopman {

class BasisPlugin : public BasisFactory {};

} // namespace koopman

#define KOOPMAN_BASIS_PLUGIN_IID "org.koopman-workbench.BasisPlugin/1.0"
Q_DECLARE_INTERFACE(koopman::BasisPlugin, KOOPMAN_BASIS_PLUGIN_IID)
