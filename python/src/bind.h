// python/src/bind.h — what the binding's source files share: the array types the module takes
// and returns, and the per-file registration functions module.cc calls.
//
// Arrays. Every point argument arrives as a float64 array of shape (M, 3), any strides (the
// Python layer, nusselt/__init__.py, turns single points and lists into such arrays and checks
// that the row counts broadcast). M is 1 or the common row count N: a single row is used for
// every output row, like numpy broadcasting. Results are new numpy arrays owned by Python.
#pragma once

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "nusselt/robust/error.h"
#include "nusselt/robust/predicates.h"

namespace nusselt::python {

namespace nb = nanobind;
using robust::Vec3;

// An input array of points: float64, shape (M, 3), CPU memory, any strides.
using Rows = nb::ndarray<const double, nb::shape<-1, 3>, nb::device::cpu>;

// A read-only view of one Rows argument with its name for messages ("c", "c1.a", "points").
class RowView {
 public:
  // A single row gets the row stride 0: it is then row i of the broadcast array for every i,
  // without a branch in the loop.
  RowView(const Rows& a, const char* name)
      : data_(a.data()),
        s0_(a.shape(0) == 1 ? 0 : a.stride(0)),
        s1_(a.stride(1)),
        rows_(a.shape(0)),
        name_(name) {}

  std::size_t rows() const { return rows_; }
  const char* name() const { return name_; }
  // Row i of the broadcast array (row 0 when this argument has a single row).
  Vec3 operator[](std::size_t i) const { return At<false>(i); }
  // The same; kUnit promises unit_columns() (the compiler then knows the column stride).
  template <bool kUnit>
  Vec3 At(std::size_t i) const {
    const double* p = data_ + static_cast<std::int64_t>(i) * s0_;
    if constexpr (kUnit) {
      return Vec3(p[0], p[1], p[2]);
    } else {
      return Vec3(p[0], p[s1_], p[2 * s1_]);
    }
  }
  // The three coordinates of a row are adjacent (column stride 1: every C-ordered array).
  bool unit_columns() const { return s1_ == 1; }
  // Throws nusselt::Error kNonFiniteInput naming `function`, the argument and the first row
  // with a NaN or an infinity.
  void CheckFinite(const char* function) const;
  // The same for broadcast row i only (returns when it is finite).
  void CheckFiniteRow(const char* function, std::size_t i) const;

 private:
  void ThrowNonFinite(const char* function, std::size_t row, const Vec3& v) const;

  const double* data_;
  std::int64_t s0_, s1_;
  std::size_t rows_;
  const char* name_;
};

// The common row count of the arguments: the largest M. Throws nusselt::Error kPrecondition
// naming `function` and two arguments whose row counts are neither equal nor 1 (the Python layer
// checks this first; this keeps the module safe when called directly).
std::size_t BroadcastRows(const char* function, const std::vector<const RowView*>& args);

// A new numpy array of n values of T, shape (n,) (or (n, k) with k > 0), zero-initialised.
template <class T>
nb::ndarray<nb::numpy, T> NewArray(std::size_t n, std::size_t k = 0) {
  const std::size_t count = k == 0 ? n : n * k;
  T* data = new T[count == 0 ? 1 : count]();  // zeroed: callers may fill only part on error
  nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<T*>(p); });
  if (k == 0) return nb::ndarray<nb::numpy, T>(data, {n}, owner);
  return nb::ndarray<nb::numpy, T>(data, {n, k}, owner);
}

// "3.5" or "nan": a coordinate for messages, as Python's repr would print it.
std::string FormatDouble(double v);
std::string FormatVec(const Vec3& v);

// The message of e without its "code: " prefix (to re-raise it with a row prepended).
std::string MessageBody(const Error& e);

void RegisterErrors(nb::module_& m);
void RegisterPredicates(nb::module_& m);
void RegisterRegion(nb::module_& m);
void RegisterScene(nb::module_& m);

}  // namespace nusselt::python
