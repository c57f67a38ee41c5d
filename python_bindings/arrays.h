#pragma once
// numpy <-> core conversions shared by the binding files.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace impasto::bindings {

namespace py = pybind11;

template <typename T>
using Array = py::array_t<T, py::array::c_style | py::array::forcecast>;

// Checks that `a` has shape (n, columns) (columns = 0: one dimension) and returns n.
inline size_t rows_of(const py::array& a, int columns, const char* name) {
  if (columns == 0) {
    if (a.ndim() != 1) throw py::value_error(std::string(name) + " must be a 1-D array");
    return size_t(a.shape(0));
  }
  if (a.ndim() != 2 || a.shape(1) != columns)
    throw py::value_error(std::string(name) + " must have shape (n, " + std::to_string(columns) + ")");
  return size_t(a.shape(0));
}

// Copies an (n, C) array into a vector of C-component GLM vectors (or scalars for C = 0).
template <typename Vec, int Columns, typename Scalar>
std::vector<Vec> to_vector(const Array<Scalar>& a, const char* name) {
  const size_t n = rows_of(a, Columns, name);
  std::vector<Vec> out(n);
  const Scalar* p = a.data();
  for (size_t i = 0; i < n; ++i) {
    if constexpr (Columns == 0) {
      out[i] = Vec(p[i]);
    } else {
      for (int c = 0; c < Columns; ++c) out[i][c] = p[i * Columns + c];
    }
  }
  return out;
}

}  // namespace impasto::bindings
