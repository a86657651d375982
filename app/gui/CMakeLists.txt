# The desktop workbench: a static library of panels (tested offscreen by tests/gui) and the
# koopman-workbench executable.
file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/*.h")
add_library(koopman_gui STATIC ${sources})
target_include_directories(koopman_gui PUBLIC "${KW_APP_DIR}")
target_link_libraries(koopman_gui PUBLIC koopman_jobs koopman_report koopman_registry koopman_core
    koopman_buildinfo Qt6::Widgets Qt6::PrintSupport Qt6::Svg QCustomPlotQt6::QCustomPlotQt6
    PRIVATE kw_warnings)
# The Control tab's reference dialog opens the shipped references: installed in share/, or,
# from a build tree, the source tree's.
target_compile_definitions(koopman_gui PRIVATE
    KW_SOURCE_REFERENCES="${CMAKE_SOURCE_DIR}/resources/references")
if(TARGET koopman_serial)
    target_link_libraries(koopman_gui PUBLIC koopman_serial Qt6::SerialPort)
    target_compile_definitions(koopman_gui PUBLIC KW_HAVE_SERIAL=1)
endif()

add_executable(koopman-workbench "${KW_APP_DIR}/main.cpp")
target_link_libraries(koopman-workbench PRIVATE koopman_gui kw_warnings)
install(TARGETS koopman-workbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
