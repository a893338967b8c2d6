find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest executable per layer; tests mirror the source tree. tests/support (fixtures, the disk
# dome, arched plans) is one library, compiled once for both.
if(FF_BUILD_UNIT_TESTS)
  file(GLOB _support CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
  add_library(fftest_support STATIC ${_support})
  target_include_directories(fftest_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fftest_support PUBLIC formfinding GTest::gtest CGAL::CGAL)  # CGAL: bench's randomPointDisk
  foreach(layer solver formfinding)
    file(GLOB_RECURSE _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
    if(_tests)
      add_executable(${layer}_tests ${_tests})
      target_link_libraries(${layer}_tests PRIVATE fftest_support formfinding GTest::gtest_main)
      if(TARGET ff_cad_readback)
        target_link_libraries(${layer}_tests PRIVATE ff_cad_readback)  # export tests read CAD files back
      endif()
      target_compile_definitions(${layer}_tests PRIVATE
        FF_SOURCE_DIR="${CMAKE_SOURCE_DIR}" FF_BINARY_DIR="${CMAKE_BINARY_DIR}"
        FF_FORMFIND="$<TARGET_FILE:formfind>")
      add_dependencies(${layer}_tests formfind)
      gtest_discover_tests(${layer}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
    endif()
  endforeach()
endif()

# End-to-end tests of the command line (shell scripts, one per file); exit 77 = skipped (a script
# that needs what this machine lacks, e.g. Slurm daemons, says why).
file(GLOB _cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(t ${_cli_tests})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${t} $<TARGET_FILE:formfind> ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt AND FF_BUILD_GUI)
  add_subdirectory(gui)
endif()

# The include arrows point one way (docs/ARCHITECTURE.md).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME layers COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check-layers.py ${CMAKE_SOURCE_DIR})
endif()

# No function over 120 lines in formfinding/, solver/, gui/, python/ (read with universal-ctags).
find_program(FF_CTAGS NAMES ctags-universal universal-ctags ctags)
if(Python3_Interpreter_FOUND AND FF_CTAGS)
  add_test(NAME function_length
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check-function-length.py ${CMAKE_SOURCE_DIR})
  add_test(NAME function_length.checker
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_function_length_test.sh
                   ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR})
endif()
