# OMPL 1.5's omplConfig.cmake gives variables, no target; its pkg-config
# file adds -std=c++14, so wrap the variables in an imported target (only
# OMPL's own include folder, as a system include: no warnings from it).
# Used by navigation/ and, installed, by HestiaConfig.cmake: the exported
# hestia::navigation links it.
find_package(ompl REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(NOT TARGET hestia_ompl)
  add_library(hestia_ompl INTERFACE IMPORTED GLOBAL)
  target_include_directories(hestia_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIR})
  target_link_libraries(hestia_ompl INTERFACE ${OMPL_LIBRARIES} Eigen3::Eigen)
endif()
