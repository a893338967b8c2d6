# Every dependency is a Debian package (see scripts/install-deps.sh); imported targets only.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(CGAL REQUIRED)
find_package(OpenCASCADE REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(DXFLIB REQUIRED IMPORTED_TARGET dxflib)

# CHOLMOD (SuiteSparse) has no CMake config on Debian 12: an imported target of our own.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(ff::cholmod INTERFACE IMPORTED)
set_target_properties(ff::cholmod PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
  INTERFACE_LINK_LIBRARIES "${CHOLMOD_LIBRARY};${SUITESPARSE_CONFIG_LIBRARY}")

# LBFGSpp is header-only (<LBFGS.h>).
find_path(LBFGSPP_INCLUDE_DIR LBFGS.h REQUIRED)
add_library(ff::lbfgspp INTERFACE IMPORTED)
set_target_properties(ff::lbfgspp PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${LBFGSPP_INCLUDE_DIR}")

if(NOT TARGET CLI11::CLI11)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  set_target_properties(CLI11::CLI11 PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${CLI11_INCLUDE_DIR}")
endif()
