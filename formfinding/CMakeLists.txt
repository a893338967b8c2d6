# The domain library (one concept per file) and the formfind command line.
file(GLOB FF_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(formfinding STATIC ${FF_SOURCES})
target_include_directories(formfinding PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(formfinding
  PUBLIC ffsolver Eigen3::Eigen OpenMeshCore nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE CGAL::CGAL PkgConfig::DXFLIB PNG::PNG
          TKernel TKMath TKG3d TKBRep TKGeomBase TKGeomAlgo TKTopAlgo TKPrim TKBO TKShHealing
          TKOffset TKXSBase TKSTEP TKSTEPBase TKSTEPAttr TKIGES TKBool TKLCAF TKXCAF TKXDESTEP TKXDEIGES)
target_compile_definitions(formfinding PUBLIC _USE_MATH_DEFINES)
ff_warnings(formfinding)

# The formfind executable: every cli/*_command.cpp registers one subcommand.
file(GLOB FF_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(formfind ${FF_CLI_SOURCES})
target_link_libraries(formfind PRIVATE formfinding CLI11::CLI11)
ff_warnings(formfind)
