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
# OCCT's CMake targets carry no include directory; its headers stay private to the export .cpp files.
target_include_directories(formfinding SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
# For tests that read exported CAD files back (OCCT readers, dxflib): link ff_cad_readback.
add_library(ff_cad_readback INTERFACE)
target_include_directories(ff_cad_readback SYSTEM INTERFACE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(ff_cad_readback INTERFACE PkgConfig::DXFLIB
  TKernel TKMath TKG3d TKBRep TKGeomBase TKGeomAlgo TKTopAlgo TKPrim TKShHealing TKXSBase
  TKSTEP TKSTEPBase TKIGES TKLCAF TKXCAF TKXDESTEP TKXDEIGES)
ff_warnings(formfinding)

# The formfind executable: every cli/*_command.cpp registers one subcommand.
file(GLOB FF_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(formfind ${FF_CLI_SOURCES})
target_link_libraries(formfind PRIVATE formfinding CLI11::CLI11)
ff_warnings(formfind)
