# `cmake --install build/release --prefix P`: P/bin/shaker, the Python package where Debian's python3 finds
# it under /usr and /usr/local (P/lib/python3.X/dist-packages), the shipped scenes and the figure templates
# under P/share/shaker, the docs under P/share/doc/shaker. `cpack -G DEB` (in the build directory) packages
# the same tree for /usr.
include(GNUInstallDirs)
install(TARGETS shaker RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/shaker/scenes
        FILES_MATCHING PATTERN "*.ini")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/figures/ DESTINATION ${CMAKE_INSTALL_DATADIR}/shaker/figures)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
if(SHAKER_BUILD_PYTHON)
  set(SHAKER_PYTHON_INSTALL_DIR
      lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
      CACHE STRING "where the Python package goes, relative to the install prefix")
  install(TARGETS _shaker LIBRARY DESTINATION ${SHAKER_PYTHON_INSTALL_DIR}/shaker)
  install(FILES ${SHAKER_PYTHON_FILES} DESTINATION ${SHAKER_PYTHON_INSTALL_DIR}/shaker)
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME shaker)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "shaker developers <shaker@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "vibrated granular monolayers: soft-sphere MD and event-driven hard spheres")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The shared libraries the binary and the module link (GSL, Boost, OpenMP, MPI, libstdc++) by dpkg-shlibdeps;
# the interpreter and numpy by name.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3 (>= 3.11), python3 (<< 3.12), python3-numpy")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox, python3-matplotlib, python3-gsd")
include(CPack)
