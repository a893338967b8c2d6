# The domain library, one static library per layer (folder), and the formfind command line.
# The arrows point one way; a layer links only the layers below it (docs/ARCHITECTURE.md):
#   base <- mesh <- plan
#           mesh <- weights <- shell <- io <- export <- study <- cli
#           mesh <- packing <- shell
# `formfinding` is every layer at once (for the CLI, the GUI, Python, tests and benchmarks).
function(ff_layer name)
  cmake_parse_arguments(L "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(ff_${name} STATIC ${_sources})
  target_include_directories(ff_${name} PUBLIC ${CMAKE_SOURCE_DIR})
  target_compile_definitions(ff_${name} PUBLIC _USE_MATH_DEFINES)
  target_link_libraries(ff_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  ff_warnings(ff_${name})
endfunction()

set(FF_OCCT_LIBS TKernel TKMath TKG3d TKBRep TKGeomBase TKGeomAlgo TKTopAlgo TKPrim TKBO TKShHealing
                 TKOffset TKXSBase TKSTEP TKSTEPBase TKSTEPAttr TKIGES TKBool TKLCAF TKXCAF TKXDESTEP TKXDEIGES)

ff_layer(base PUBLIC Eigen3::Eigen Threads::Threads nlohmann_json::nlohmann_json)
ff_layer(mesh PUBLIC ff_base OpenMeshCore)
ff_layer(plan PUBLIC ff_mesh nlohmann_json::nlohmann_json PRIVATE CGAL::CGAL PkgConfig::DXFLIB)
ff_layer(weights PUBLIC ff_mesh ffsolver)
ff_layer(packing PUBLIC ff_mesh ffsolver PRIVATE CGAL::CGAL)
ff_layer(shell PUBLIC ff_weights ff_packing nlohmann_json::nlohmann_json PRIVATE PNG::PNG)
ff_layer(io PUBLIC ff_shell ff_plan nlohmann_json::nlohmann_json)
ff_layer(export PUBLIC ff_io PRIVATE PkgConfig::DXFLIB ${FF_OCCT_LIBS})
# OCCT's CMake targets carry no include directory; its headers stay private to the export .cpp files.
target_include_directories(ff_export SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
ff_layer(study PUBLIC ff_export PRIVATE ${CMAKE_DL_LIBS})

add_library(formfinding INTERFACE)
target_link_libraries(formfinding INTERFACE ff_study ff_export ff_io ff_shell ff_packing ff_weights ff_plan ff_mesh ff_base)

# For tests that read exported CAD files back (OCCT readers, dxflib): link ff_cad_readback.
add_library(ff_cad_readback INTERFACE)
target_include_directories(ff_cad_readback SYSTEM INTERFACE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(ff_cad_readback INTERFACE PkgConfig::DXFLIB
  TKernel TKMath TKG3d TKBRep TKGeomBase TKGeomAlgo TKTopAlgo TKPrim TKShHealing TKXSBase
  TKSTEP TKSTEPBase TKIGES TKLCAF TKXCAF TKXDESTEP TKXDEIGES)

# The formfind executable: every cli/*_command.cpp registers one subcommand.
file(GLOB FF_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(formfind ${FF_CLI_SOURCES})
target_link_libraries(formfind PRIVATE formfinding CLI11::CLI11)
ff_warnings(formfind)
