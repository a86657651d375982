#pragma once
/// @file PluginApiVersion.h
/// @brief The plugin API version: what a plugin's metadata `apiVersion` must equal for the
/// registry to load it. Part of the installed SDK (docs/plugins.md says what bumps it).
///
/// History: 1 the first factories; 2 the factories gained the kernel-route virtuals
/// (createKernel, kernelRouteEstimate, createKernelRoute), so a plugin built against 1 has
/// another vtable and must not load.

namespace koopman {

constexpr int kPluginApiVersion = 2;

} // namespace koopman
