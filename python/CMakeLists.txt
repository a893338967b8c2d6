# Python bindings: `import formfinding` (pybind11 + numpy). The module is built into
# ${CMAKE_BINARY_DIR}/python, so `PYTHONPATH=build/python python3 projects/study.py` works.
# Debian's interpreter (/usr/bin/python3, which has python3-numpy) is preferred over any other
# python3 on PATH (pyenv shims etc.); pass -DPython_EXECUTABLE=... to choose another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the bindings")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT pybind11_FOUND OR NOT Python_FOUND)
  message(WARNING "pybind11 or Python development files not found: the Python module formfinding is not built "
                  "(apt-get install pybind11-dev python3-dev python3-numpy)")
  return()
endif()

pybind11_add_module(ffpython MODULE NO_EXTRAS formfinding_module.cpp study_bindings.cpp)  # NO_EXTRAS: no LTO (a minute of linking)
set_target_properties(ffpython PROPERTIES OUTPUT_NAME formfinding
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(ffpython PRIVATE formfinding)
ff_warnings(ffpython)

if(FF_BUILD_TESTS)
  enable_testing()  # (the top level enables it after this folder; CTest needs it here already)
  # The example study (projects/study.py) solves a load sweep and checks equilibrium from the arrays.
  add_test(NAME python.study
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
                   ${Python_EXECUTABLE} ${CMAKE_SOURCE_DIR}/projects/study.py --out ${CMAKE_BINARY_DIR}/python_study_out)
  set_tests_properties(python.study PROPERTIES TIMEOUT 600)
  add_test(NAME python.bindings
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
                   ${Python_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/python/bindings_test.py ${CMAKE_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/python_bindings_out)
  set_tests_properties(python.bindings PROPERTIES TIMEOUT 600)
  # formfinding.study here and on a dask.distributed LocalCluster of 2 worker processes; exit 77 =
  # skipped (no dask.distributed).
  add_test(NAME python.study_dask
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
                   ${Python_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/python/study_dask_test.py ${CMAKE_SOURCE_DIR}
                   $<TARGET_FILE:formfind> ${CMAKE_BINARY_DIR}/python_study_dask_out)
  set_tests_properties(python.study_dask PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
