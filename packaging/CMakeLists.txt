# Install layout and CPack: binaries in bin/, core libraries in lib/, plugins in
# lib/koopman-workbench/plugins (where the registry looks, next to the binary).
install(FILES koopman-workbench.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
set(CPACK_PACKAGE_NAME "koopman-workbench")
set(CPACK_PACKAGE_CONTACT "Koopman Workbench developers")
set(CPACK_GENERATOR "TGZ")
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libqt6widgets6, libqt6serialport6, libqt6svg6, libqcustomplot2.1-qt6, libmatio11, libopenblas0, liblapacke")
include(CPack)
