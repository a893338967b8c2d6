#pragma once
// The study functions of the `formfinding` module (study_bindings.cpp): study() and the task type
// its Dask runner sends to the workers.
#include <pybind11/pybind11.h>

namespace ffpy {

void defineStudy(pybind11::module_& m);

}  // namespace ffpy
