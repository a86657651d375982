# The Debian packages and the plugin SDK (issue 15), on the built tree as it is: cpack and
# cmake --install run in the release build dir, nothing is rebuilt. Label `package`.
function(kw_package_test name source)
    kw_add_test(${name} SOURCES ${source} PackageSupport.h LIBS Qt6::Gui LABELS package
                TIMEOUT 900)
    list(JOIN KW_SDK_HEADERS "," sdk_headers)
    list(JOIN KW_ICON_SIZES "," icon_sizes)
    target_compile_definitions(${name} PRIVATE
        KW_BUILD_DIR="${CMAKE_BINARY_DIR}"
        KW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
        KW_PROJECT_VERSION="${PROJECT_VERSION}"
        KW_CMAKE_COMMAND="${CMAKE_COMMAND}"
        KW_CPACK_COMMAND="${CMAKE_CPACK_COMMAND}"
        KW_PLUGIN_INSTALL_DIR="${KW_PLUGIN_INSTALL_DIR}"
        KW_DATA_SUBDIR="${KW_DATA_SUBDIR}"
        KW_APPSTREAM_ID="${KW_APPSTREAM_ID}"
        "KW_ICON_SIZES=\"${icon_sizes}\""
        "KW_SDK_HEADERS=\"${sdk_headers}\""
        KW_SDK_INCLUDE_SUBDIR="${KW_SDK_INCLUDE_SUBDIR}"
        KW_SDK_CMAKE_SUBDIR="${KW_SDK_CMAKE_SUBDIR}"
        KW_PLUGIN_API_VERSION=${KW_PLUGIN_API_VERSION})
    # Everything the install rules copy must be built first.
    get_property(plugins GLOBAL PROPERTY KW_PLUGIN_TARGETS)
    add_dependencies(${name} koopman-cli kw_package_files ${plugins})
    if(TARGET koopman-workbench)
        add_dependencies(${name} koopman-workbench)
    endif()
endfunction()

if(TARGET koopman-workbench)
    kw_package_test(test_deb_package DebPackageTest.cpp)
endif()
kw_package_test(test_sdk_plugin SdkPluginTest.cpp)
