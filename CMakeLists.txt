cmake_minimum_required(VERSION 3.20)
project(formfinding VERSION 0.1 LANGUAGES CXX C)

# Self-supporting shells from weighted triangulations (de Goes et al. 2014, §6.1, §6.3).
# Layers: solver (numerics) <- formfinding (domain library + formfind CLI) <- gui (Qt 6).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(FF_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
# The GoogleTest unit tests (solver_tests, formfinding_tests). The test command builds them once, in its
# sanitizer tree; its Release tree builds the product and the end-to-end tests (CLI, GUI, Python) only.
option(FF_BUILD_UNIT_TESTS "Build the unit test executables (with FF_BUILD_TESTS)" ON)
option(FF_BUILD_GUI "Build the Qt 6 GUI formfind-gui" ON)
option(FF_BUILD_BENCH "Build the benchmarks" ON)
option(FF_BUILD_PYTHON "Build the Python bindings" ON)
option(FF_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FF_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)

if(FF_SANITIZE)
  # clang's "undefined" includes float-cast-overflow (a double out of an integer's range); gcc's does not.
  set(_ubsan undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    set(_ubsan undefined,float-cast-overflow)
  endif()
  add_compile_options(-fsanitize=address,${_ubsan} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,${_ubsan})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(FormfindingDependencies)

function(ff_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter -Wno-deprecated-copy
                                           $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
endfunction()

add_subdirectory(solver)
add_subdirectory(formfinding)
if(FF_BUILD_GUI)
  add_subdirectory(gui)
endif()
if(FF_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FF_BUILD_PYTHON AND EXISTS ${CMAKE_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()
if(FF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FF_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(fuzz)
endif()
