# Generic numerics: no meshes, no Qt.
file(GLOB FF_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ffsolver STATIC ${FF_SOLVER_SOURCES})
target_include_directories(ffsolver PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ffsolver PUBLIC Eigen3::Eigen ff::cholmod ff::lbfgspp PRIVATE PkgConfig::IPOPT)
ff_warnings(ffsolver)
