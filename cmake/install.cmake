# cmake --install: the binaries, the rules and their saved state, the
# bundled houses and the examples, in the FHS layout that
# hestia/kb/resources.hpp looks for beside the binary:
#   <prefix>/bin/hestia, hestia-full
#   <prefix>/share/hestia/{prolog/*.pl, hestia-rules.prc, facts/, examples/,
#                          people/cohort/ (ORL faces, with their credit)}
#   <prefix>/include/hestia/{kb,navigation}/*.hpp, <prefix>/lib/*.a
#   <prefix>/lib/cmake/Hestia/: find_package(Hestia) gives hestia::kb and
#   hestia::navigation
# and CPack's .deb of the same tree. docs/install.md says how to use them.
include(CMakePackageConfigHelpers)

set(HESTIA_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/hestia)
set(HESTIA_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/Hestia)

install(TARGETS hestia hestia-full RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The rule modules by glob, so added, renamed or moved modules need no edit
# here (their .plt tests stay in the source tree). The saved state is
# installed after them and keeps its build time (CMake copies file times),
# so Engine::rules_state() finds it newer than every module, as in the
# build tree.
file(GLOB HESTIA_INSTALL_RULES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/kb/prolog/*.pl)
install(FILES ${HESTIA_INSTALL_RULES} DESTINATION ${HESTIA_INSTALL_DATADIR}/prolog)
install(FILES ${HESTIA_RULES_STATE_FILE} DESTINATION ${HESTIA_INSTALL_DATADIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/facts/ DESTINATION ${HESTIA_INSTALL_DATADIR}/facts)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${HESTIA_INSTALL_DATADIR}/examples)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/people/ DESTINATION ${HESTIA_INSTALL_DATADIR}/people)

# The libraries other projects can build on, with their public headers.
set_target_properties(hestia_kb PROPERTIES EXPORT_NAME kb)
set_target_properties(hestia_navigation PROPERTIES EXPORT_NAME navigation)
# navigation's read_pcd links the PCD header check (perception/pcd), its
# map loader the image header check (perception/image).
set_target_properties(hestia_pcd_header PROPERTIES EXPORT_NAME pcd_header)
set_target_properties(hestia_image_header PROPERTIES EXPORT_NAME image_header)
install(TARGETS hestia_kb hestia_navigation hestia_pcd_header hestia_image_header EXPORT HestiaTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/kb/include/hestia/kb DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hestia)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/navigation/include/hestia/navigation
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hestia)
install(EXPORT HestiaTargets NAMESPACE hestia:: DESTINATION ${HESTIA_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/HestiaConfig.cmake.in
  ${PROJECT_BINARY_DIR}/HestiaConfig.cmake
  INSTALL_DESTINATION ${HESTIA_INSTALL_CMAKEDIR}
  PATH_VARS HESTIA_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/HestiaConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/HestiaConfig.cmake ${PROJECT_BINARY_DIR}/HestiaConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/HestiaOmpl.cmake
        DESTINATION ${HESTIA_INSTALL_CMAKEDIR})

# cpack -G DEB: one package, hestia_<version>_<arch>.deb, for Debian 12.
# Its saved rules state only loads into the SWI-Prolog it was made with, so
# the package depends on exactly the swi-prolog-nox version of this build
# (dpkg-query at configure time). The other dependencies come from
# dpkg-shlibdeps (sqlite, OpenCV, PCL, OMPL, OctoMap, libedit, cpp-httplib,
# libsodium, ...), plus
# the font the pictures are drawn with.
execute_process(COMMAND dpkg-query -W -f=\${Version} swi-prolog-nox
  OUTPUT_VARIABLE HESTIA_SWIPL_DEB_VERSION RESULT_VARIABLE _swipl_deb ERROR_QUIET)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core, tzdata")  # tzdata: the zone rules tasks use (time_zone.hpp)
if(_swipl_deb EQUAL 0 AND HESTIA_SWIPL_DEB_VERSION)
  string(PREPEND CPACK_DEBIAN_PACKAGE_DEPENDS "swi-prolog-nox (= ${HESTIA_SWIPL_DEB_VERSION}), ")
else()
  message(STATUS "swi-prolog-nox is not a Debian package here: the .deb will not pin its version")
endif()
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME hestia)
set(CPACK_PACKAGE_VENDOR "Hestia")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Knowledge base and controller of an assistive home robot")
set(CPACK_PACKAGE_CONTACT "Hestia maintainers <hestia@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON)  # no debug info (and no build paths in it) in the package
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/package)
include(CPack)
