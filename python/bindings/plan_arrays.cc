#include "python/bindings/plan_arrays.h"

#include <cmath>

#include "common/input_error.h"

namespace sage::python {

namespace py = pybind11;

std::string ShapeText(const std::vector<py::ssize_t>& shape) {
  std::string text = "(";
  for (size_t i = 0; i < shape.size(); ++i) {
    text += (i ? ", " : "") + (shape[i] < 0 ? std::string("n") : std::to_string(shape[i]));
  }
  return text + (shape.size() == 1 ? ",)" : ")");
}

JointSample VelocitiesFromArray(const py::handle& velocities, size_t num_robots,
                                const std::string& what) {
  const auto n = static_cast<py::ssize_t>(num_robots);
  const std::string expected = "expected shape (" + std::to_string(n) + ", " +
                               std::to_string(kPredSteps) + ", 2) for the scenario's " +
                               std::to_string(n) + " robots";
  const py::array any = py::array::ensure(velocities);
  if (!any)
    throw InputError(what + ": " + expected + ", got a " +
                     py::str(velocities.get_type()).cast<std::string>());
  if (any.ndim() != 3 || any.shape(0) != n || any.shape(1) != kPredSteps || any.shape(2) != 2) {
    throw InputError(what + ": " + expected + ", got " +
                     ShapeText({any.shape(), any.shape() + any.ndim()}));
  }
  const auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(any);
  if (!v)
    throw InputError(what + ": expected numbers, got an array of " +
                     py::str(any.dtype()).cast<std::string>());
  const auto a = v.unchecked<3>();
  JointSample sample(num_robots);
  for (py::ssize_t j = 0; j < n; ++j) {
    for (py::ssize_t t = 0; t < kPredSteps; ++t) {
      for (py::ssize_t c = 0; c < 2; ++c) {
        if (!std::isfinite(a(j, t, c))) {
          throw InputError(what + "[" + std::to_string(j) + ", " + std::to_string(t) + ", " +
                           std::to_string(c) + "]: not a finite number");
        }
      }
      sample[j][t] = Eigen::Vector2d(a(j, t, 0), a(j, t, 1));
    }
  }
  return sample;
}

}  // namespace sage::python
