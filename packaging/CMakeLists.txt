# Install layout and CPack: binaries in bin/, core libraries in lib/, plugins in
# lib/koopman-workbench/plugins (where the registry looks, next to the binary), the desktop
# entry, icons, AppStream metadata, man page and demo session in share/. Two components:
# `runtime` (the koopman-workbench .deb) and `dev` (koopman-workbench-dev: the plugin SDK,
# packaging/sdk). `cpack -G DEB` in the build tree builds both; tests/package checks them.
set(KW_DATA_SUBDIR "${CMAKE_INSTALL_DATADIR}/koopman-workbench")
set(KW_APPSTREAM_ID "io.github.koopman_workbench.KoopmanWorkbench")

install(FILES koopman-workbench.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${KW_APPSTREAM_ID}.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(DIRECTORY "${CMAKE_SOURCE_DIR}/resources/demo-session" DESTINATION ${KW_DATA_SUBDIR}
        PATTERN "__pycache__" EXCLUDE)
# The reference trajectories of koopman-cli control (docs/control.md), with their generator.
install(DIRECTORY "${CMAKE_SOURCE_DIR}/resources/references" DESTINATION ${KW_DATA_SUBDIR}
        PATTERN "__pycache__" EXCLUDE)

# The icon: the SVG as the scalable one, and PNGs at the hicolor sizes rendered from it at
# build time by Qt's own SVG renderer (no rasterizer beyond the Qt the GUI builds against).
set(KW_ICON_SVG "${CMAKE_SOURCE_DIR}/resources/koopman-workbench.svg")
set(KW_ICON_SIZES 16 32 48 64 128 256)
add_executable(kw_render_icon icons/RenderIcon.cpp)
target_link_libraries(kw_render_icon PRIVATE Qt6::Gui Qt6::Svg kw_warnings)
# A build tool, not a user's binary: kept out of bin/.
set_target_properties(kw_render_icon PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
set(icon_pngs "")
foreach(size IN LISTS KW_ICON_SIZES)
    set(dir "${CMAKE_CURRENT_BINARY_DIR}/icons/${size}x${size}")
    set(png "${dir}/koopman-workbench.png")
    # A sanitizer build runs its own tools: a leak report at exit must not fail the build.
    add_custom_command(OUTPUT "${png}"
        COMMAND ${CMAKE_COMMAND} -E make_directory "${dir}"
        COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
                $<TARGET_FILE:kw_render_icon> "${KW_ICON_SVG}" ${size} "${png}"
        DEPENDS kw_render_icon "${KW_ICON_SVG}"
        COMMENT "Rendering the ${size}x${size} icon" VERBATIM)
    list(APPEND icon_pngs "${png}")
    install(FILES "${png}" DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps)
endforeach()
install(FILES "${KW_ICON_SVG}" DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)

# The man page of koopman-cli, from its --help and each command's (packaging/man/ManPage.cmake):
# after the CLI and every plugin, whose parameters the options of fit and sweep list.
set(KW_MAN_PAGE "${CMAKE_CURRENT_BINARY_DIR}/man/koopman-cli.1")
get_property(kw_man_plugins GLOBAL PROPERTY KW_PLUGIN_TARGETS)
find_program(KW_GZIP gzip)
set(man_compress "")
set(man_installed "${KW_MAN_PAGE}")
if(KW_GZIP)
    # Debian ships man pages compressed, without a time stamp (-n) so the build is reproducible.
    set(man_compress COMMAND "${KW_GZIP}" -9nf "${KW_MAN_PAGE}")
    set(man_installed "${KW_MAN_PAGE}.gz")
endif()
add_custom_command(OUTPUT "${man_installed}"
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0 QT_QPA_PLATFORM=offscreen
            ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:koopman-cli> -DVERSION=${PROJECT_VERSION}
            -DOUT=${KW_MAN_PAGE} -P "${CMAKE_CURRENT_SOURCE_DIR}/man/ManPage.cmake"
    ${man_compress}
    DEPENDS koopman-cli ${kw_man_plugins} "${CMAKE_CURRENT_SOURCE_DIR}/man/ManPage.cmake"
    COMMENT "Writing the koopman-cli man page from its --help" VERBATIM)
install(FILES "${man_installed}" DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# Built with everything else, so that `cpack` in a built tree finds every file it installs.
add_custom_target(kw_package_files ALL DEPENDS ${icon_pngs} "${man_installed}")

add_subdirectory(sdk)

# What the package tests check against (tests/package).
set(KW_APPSTREAM_ID "${KW_APPSTREAM_ID}" PARENT_SCOPE)
set(KW_ICON_SIZES "${KW_ICON_SIZES}" PARENT_SCOPE)
set(KW_DATA_SUBDIR "${KW_DATA_SUBDIR}" PARENT_SCOPE)
foreach(var KW_SDK_HEADERS KW_SDK_INCLUDE_SUBDIR KW_SDK_CMAKE_SUBDIR KW_PLUGIN_API_VERSION)
    set(${var} "${${var}}" PARENT_SCOPE)
endforeach()

set(CPACK_PACKAGE_NAME "koopman-workbench")
set(CPACK_PACKAGE_VENDOR "Koopman Workbench developers")
set(CPACK_PACKAGE_CONTACT "Koopman Workbench developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_GENERATOR "TGZ")
set(CPACK_COMPONENTS_ALL runtime dev)
# One string each (a summary line, then the long description): separate arguments to set()
# would become a list, and its semicolons would land in the control file.
string(CONCAT CPACK_COMPONENT_RUNTIME_DESCRIPTION
    "Data-driven Koopman modeling workbench for soft robots\n"
    "Fits Koopman linear, bilinear and nonlinear models (EDMD) on five basis families and a\n"
    "subspace-identified state-space baseline to recorded input/output runs, sweeps every\n"
    "basis, model and degree into a report, and records runs live from a rig: the\n"
    "koopman-workbench desktop application, the koopman-cli command line and the plugins.")
string(CONCAT CPACK_COMPONENT_DEV_DESCRIPTION
    "Koopman Workbench plugin SDK\n"
    "Headers and a CMake package (find_package(KoopmanWorkbench), target\n"
    "KoopmanWorkbench::sdk) for writing basis plugins outside the workbench's tree.")
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME "koopman-workbench")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION "science")
# The runtime's Depends come from dpkg-shlibdeps over every binary, library and plugin; the
# window needs a platform plugin, which Qt loads at run time (no ELF dependency to see).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "qt6-qpa-plugins")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME "koopman-workbench-dev")
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION "libdevel")
set(CPACK_DEBIAN_DEV_PACKAGE_ARCHITECTURE "all")
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "koopman-workbench (= ${PROJECT_VERSION}), qt6-base-dev, libeigen3-dev, nlohmann-json3-dev, cmake")
include(CPack)
