# The plugin SDK (the `dev` component, koopman-workbench-dev): what an outside basis plugin
# compiles against, installed under include/koopman-workbench/ with a CMake package
# (find_package(KoopmanWorkbench) -> KoopmanWorkbench::sdk). docs/plugins.md.
#
# The headers are the include closure of a basis plugin (koopman/plugin/BasisPluginAdapter.h
# and what it includes), plus the exceptions a basis throws, the graded multi-index walk and
# the API version. Every one is header-only over Qt Core, Eigen, nlohmann-json and the
# standard library, so the SDK is an INTERFACE target and a plugin links none of our
# libraries. Not installed: the model plugin interface (koopman/plugin/ModelPlugin.h), whose
# closure pulls in the session, part and model-config types with functions compiled into
# libkoopman-data and libkoopman-models.
set(KW_SDK_HEADERS
    koopman/Error.h
    koopman/Types.h
    koopman/lifting/Basis.h
    koopman/lifting/BasisFactory.h
    koopman/lifting/FamilyBasisFactory.h
    koopman/lifting/LiftedKernel.h
    koopman/lifting/MultiIndex.h
    koopman/plugin/BasisPlugin.h
    koopman/plugin/BasisPluginAdapter.h
    koopman/schema/PluginApiVersion.h)
set(KW_SDK_INCLUDE_SUBDIR "${CMAKE_INSTALL_INCLUDEDIR}/koopman-workbench")
# Architecture-independent (headers and CMake only), like the -dev package.
set(KW_SDK_CMAKE_SUBDIR "${CMAKE_INSTALL_DATADIR}/cmake/KoopmanWorkbench")
foreach(header IN LISTS KW_SDK_HEADERS)
    get_filename_component(subdir "${header}" DIRECTORY)
    install(FILES "${CMAKE_SOURCE_DIR}/core/include/${header}"
            DESTINATION "${KW_SDK_INCLUDE_SUBDIR}/${subdir}" COMPONENT dev)
endforeach()

# The one number a plugin's metadata must state ("apiVersion"), read from the header that
# defines it so that the package and the registry never disagree.
file(STRINGS "${CMAKE_SOURCE_DIR}/core/include/koopman/schema/PluginApiVersion.h" api_line
     REGEX "kPluginApiVersion = [0-9]+;")
string(REGEX MATCH "[0-9]+" KW_PLUGIN_API_VERSION "${api_line}")
if(NOT KW_PLUGIN_API_VERSION)
    message(FATAL_ERROR "packaging/sdk: no kPluginApiVersion in koopman/schema/PluginApiVersion.h")
endif()

include(CMakePackageConfigHelpers)
configure_package_config_file(KoopmanWorkbenchConfig.cmake.in
    "${CMAKE_CURRENT_BINARY_DIR}/KoopmanWorkbenchConfig.cmake"
    INSTALL_DESTINATION "${KW_SDK_CMAKE_SUBDIR}"
    PATH_VARS KW_SDK_INCLUDE_SUBDIR KW_PLUGIN_INSTALL_DIR)
# 0.x: a minor release may change the SDK, so only the same major.minor is compatible.
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/KoopmanWorkbenchConfigVersion.cmake"
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/KoopmanWorkbenchConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/KoopmanWorkbenchConfigVersion.cmake"
        DESTINATION "${KW_SDK_CMAKE_SUBDIR}" COMPONENT dev)

set(KW_SDK_HEADERS "${KW_SDK_HEADERS}" PARENT_SCOPE)
set(KW_SDK_INCLUDE_SUBDIR "${KW_SDK_INCLUDE_SUBDIR}" PARENT_SCOPE)
set(KW_SDK_CMAKE_SUBDIR "${KW_SDK_CMAKE_SUBDIR}" PARENT_SCOPE)
set(KW_PLUGIN_API_VERSION "${KW_PLUGIN_API_VERSION}" PARENT_SCOPE)
