// The extension module _flocksim: the C++ half of the Python package flocksim
// (python/flocksim/__init__.py re-exports it; docs/python.md).
#include <fmt/format.h>

#include "common.hpp"
#include "observation.hpp"
#include "flocksim/errors.hpp"
#include "flocksim/sweep.hpp"

namespace flocksim::python {

py::array points_view(const std::vector<Vec3>& points, py::handle owner) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
  const auto n = static_cast<py::ssize_t>(points.size());
  // A null pointer is refused by numpy even for zero rows.
  static const double empty[3] = {0, 0, 0};
  const double* data = points.empty() ? empty : points.data()->data();
  py::array a(py::dtype::of<double>(), {n, py::ssize_t{3}},
              {static_cast<py::ssize_t>(sizeof(Vec3)), static_cast<py::ssize_t>(sizeof(double))}, data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::array points_copy(const std::vector<Vec3>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) w(static_cast<py::ssize_t>(i), k) = points[i][k];
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::array vec_copy(const Vec3& v) {
  py::array_t<double> a(3);
  auto w = a.mutable_unchecked<1>();
  for (int k = 0; k < 3; ++k) w(k) = v[k];
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

Vec3 to_vec3(py::handle value, const char* what) {
  const py::array_t<double, py::array::c_style | py::array::forcecast> a = py::array_t<double>::ensure(value);
  if (!a || a.ndim() != 1 || (a.size() != 2 && a.size() != 3))
    throw py::value_error(fmt::format("{}: expected 2 or 3 numbers", what));
  const double* d = a.data();
  return Vec3(d[0], d[1], a.size() == 3 ? d[2] : 0.0);
}

namespace {

// flocksim.ScenarioError(text, issues), with the text the CLI prints.
void raise_scenario_error(const ScenarioError& e) {
  py::object cls = py::module_::import("flocksim._errors").attr("ScenarioError");
  py::object issue = py::module_::import("flocksim._errors").attr("ScenarioIssue");
  py::list issues;
  std::string text;
  for (const ScenarioIssue& i : e.issues()) {
    issues.append(issue(i.file, i.line, i.column, i.key_path, i.message, i.option, i.str()));
    text += "error: " + i.str() + "\n";
  }
  text += fmt::format("{} error{} found", e.issues().size(), e.issues().size() == 1 ? "" : "s");
  py::object exc = cls(text, issues);
  PyErr_SetObject(cls.ptr(), exc.ptr());
}

}  // namespace

}  // namespace flocksim::python

PYBIND11_MODULE(_flocksim, m) {
  using namespace flocksim::python;
  m.doc() = "The C++ engine of flocksim; import the package `flocksim` instead.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const flocksim::ScenarioError& e) {
      raise_scenario_error(e);
    } catch (const flocksim::SweepError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  bind_scenario(m);
  bind_simulation(m);
  bind_batch(m);
  bind_observation(m);
  bind_controllers(m);
  bind_parallel_env(m);
}
