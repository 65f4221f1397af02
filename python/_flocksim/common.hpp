// What the binding files of the Python extension _flocksim share.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "flocksim/scenario.hpp"

namespace flocksim::python {

namespace py = pybind11;

/// A loaded scenario with the text it was loaded from: sweeps reload it per
/// cell, and a run directory keeps it (scenario.yaml), as the CLI does.
struct PyScenario {
  Scenario scenario;
  std::string text;                          ///< YAML text as read (before the overrides)
  std::string path;                          ///< file as given, "<dict>" for a dict
  std::vector<ScenarioOverride> overrides;   ///< applied in order on top of `text`
};
using ScenarioPtr = std::shared_ptr<const PyScenario>;

/// A read-only N×3 float64 view of `points`, kept alive by `owner` (zero-copy).
py::array points_view(const std::vector<Vec3>& points, py::handle owner);
/// A read-only N×3 float64 copy of `points`.
py::array points_copy(const std::vector<Vec3>& points);
/// A length-3 float64 copy of `v`.
py::array vec_copy(const Vec3& v);
/// A Vec3 from a length-2 (z = 0) or length-3 sequence; throws ValueError otherwise.
Vec3 to_vec3(py::handle value, const char* what);
/// Python float of `v` with ±inf kept (JSON null would lose it).
inline py::float_ number(double v) { return py::float_(v); }

void bind_scenario(py::module_& m);
void bind_simulation(py::module_& m);
void bind_batch(py::module_& m);
void bind_controllers(py::module_& m);
void bind_parallel_env(py::module_& m);

}  // namespace flocksim::python
