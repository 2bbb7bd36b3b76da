// python/src/errors.cc — nusselt::Error becomes a Python exception, and the shared helpers of
// bind.h.
//
// The exception classes are defined in Python (nusselt/__init__.py: Error, InputError(Error,
// ValueError), FileError(Error, OSError)) and handed to the module by _set_exception_types when
// the package is imported; kBadFile raises FileError, every other code InputError, with the C++
// message unchanged ("bad-file: PATH:LINE: reason") and .code the code name ("bad-file").
// Before that (the module imported on its own, e.g. by stubgen) the builtin ValueError and
// OSError are raised. Any other C++ exception is left to nanobind's own translation
// (std::bad_alloc -> MemoryError, others -> RuntimeError), so nothing crashes the interpreter.
#include <cmath>
#include <cstdio>

#include "bind.h"

using namespace nanobind::literals;

namespace nusselt::python {
namespace {

PyObject* g_input_error = nullptr;  // owned references, kept for the process's lifetime
PyObject* g_file_error = nullptr;

void Raise(const Error& e) {
  PyObject* type = e.code() == ErrorCode::kBadFile
                       ? (g_file_error != nullptr ? g_file_error : PyExc_OSError)
                       : (g_input_error != nullptr ? g_input_error : PyExc_ValueError);
  PyObject* value = PyObject_CallFunction(type, "s", e.what());
  if (value == nullptr) return;  // the call set its own exception
  PyObject* code = PyUnicode_FromString(ErrorCodeName(e.code()));
  if (code != nullptr) {
    if (PyObject_SetAttrString(value, "code", code) != 0) PyErr_Clear();
    Py_DECREF(code);
  }
  PyErr_SetObject(type, value);
  Py_DECREF(value);
}

}  // namespace

void RowView::ThrowNonFinite(const char* function, std::size_t row, const Vec3& v) const {
  throw Error(ErrorCode::kNonFiniteInput, std::string(function) + ": argument " + name_ + ", row " +
                                              std::to_string(row) + ": non-finite coordinate " +
                                              FormatVec(v));
}

void RowView::CheckFinite(const char* function) const {
  for (std::size_t i = 0; i < rows_; ++i) {
    const Vec3 v = (*this)[i];
    if (!robust::IsFinite(v)) ThrowNonFinite(function, i, v);
  }
}

void RowView::CheckFiniteRow(const char* function, std::size_t i) const {
  const Vec3 v = (*this)[i];
  if (!robust::IsFinite(v)) ThrowNonFinite(function, rows_ == 1 ? 0 : i, v);
}

std::size_t BroadcastRows(const char* function, const std::vector<const RowView*>& args) {
  std::size_t n = 1;
  const RowView* first = nullptr;
  for (const RowView* a : args) {
    if (a->rows() == 1) continue;
    if (first == nullptr) {
      first = a;
      n = a->rows();
    } else if (a->rows() != n) {
      throw Error(ErrorCode::kPrecondition, std::string(function) + ": arguments " + first->name() +
                                                " (" + std::to_string(n) + " rows) and " +
                                                a->name() + " (" + std::to_string(a->rows()) +
                                                " rows) do not broadcast");
    }
  }
  for (const RowView* a : args) {
    if (a->rows() == 0) return 0;
  }
  return n;
}

std::string FormatDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string FormatVec(const Vec3& v) {
  // One snprintf rather than a chain of operator+ (GCC 12 at -O3 reports a false -Wrestrict on
  // such chains).
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%s, %s, %s)", FormatDouble(v.x).c_str(),
                FormatDouble(v.y).c_str(), FormatDouble(v.z).c_str());
  return buf;
}

std::string MessageBody(const Error& e) {
  const std::string what = e.what();
  const std::string prefix = std::string(ErrorCodeName(e.code())) + ": ";
  return what.compare(0, prefix.size(), prefix) == 0 ? what.substr(prefix.size()) : what;
}

void RegisterErrors(nb::module_& m) {
  m.def(
      "_set_exception_types",
      [](nb::handle input_error, nb::handle file_error) {
        if (!PyType_Check(input_error.ptr()) || !PyType_Check(file_error.ptr())) {
          throw nb::type_error("_set_exception_types: expected two exception classes");
        }
        Py_XDECREF(g_input_error);
        Py_XDECREF(g_file_error);
        g_input_error = nb::borrow(input_error).release().ptr();
        g_file_error = nb::borrow(file_error).release().ptr();
      },
      "input_error"_a, "file_error"_a,
      "The classes nusselt::Error becomes (called by the package nusselt on import).");

  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const Error& e) {
      Raise(e);
    }
  });
}

}  // namespace nusselt::python
