// python/src/errors.cc — nusselt::Error becomes a Python exception, and the shared helpers of
// bind.h.
//
// The exception classes (module attributes, re-exported by the package):
//   nusselt.Error(Exception)              base of everything nusselt raises; .code is the C++
//                                         code name ("non-finite-input", "bad-file", ...);
//   nusselt.InputError(Error, ValueError) bad arguments: non-finite input, a violated
//                                         precondition, degenerate input, a bad option;
//   nusselt.FileError(Error, OSError)     a missing, unreadable or malformed file (kBadFile).
// The message is the C++ message unchanged ("bad-file: PATH:LINE: reason"). Any other C++
// exception is left to nanobind's own translation (std::bad_alloc -> MemoryError, others ->
// RuntimeError), so nothing crashes the interpreter.
#include <cmath>
#include <cstdio>

#include "bind.h"

namespace nusselt::python {
namespace {

PyObject* g_error = nullptr;
PyObject* g_input_error = nullptr;
PyObject* g_file_error = nullptr;

PyObject* NewException(const char* name, const char* doc, PyObject* bases) {
  PyObject* type = PyErr_NewExceptionWithDoc(name, doc, bases, nullptr);
  if (type == nullptr) throw nb::python_error();
  return type;
}

void Raise(const Error& e) {
  PyObject* type = e.code() == ErrorCode::kBadFile ? g_file_error : g_input_error;
  PyObject* value = PyObject_CallFunction(type, "s", e.what());
  if (value == nullptr) return;  // the call set its own exception
  PyObject* code = PyUnicode_FromString(ErrorCodeName(e.code()));
  if (code != nullptr) {
    PyObject_SetAttrString(value, "code", code);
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
  g_error = NewException("nusselt.Error",
                         "Base of the exceptions nusselt raises: a nusselt::Error of the C++ "
                         "library. `code` is its code name (non-finite-input, precondition, "
                         "degenerate-input, bad-file, bad-option); the message is the C++ one.",
                         PyExc_Exception);
  PyObject* input_bases = PyTuple_Pack(2, g_error, PyExc_ValueError);
  g_input_error = NewException("nusselt.InputError",
                               "Bad arguments (a ValueError): non-finite coordinates, a "
                               "violated precondition, degenerate input, a bad option.",
                               input_bases);
  Py_DECREF(input_bases);
  PyObject* file_bases = PyTuple_Pack(2, g_error, PyExc_OSError);
  g_file_error = NewException("nusselt.FileError",
                              "A missing, unreadable or malformed file (an OSError); the message "
                              "names the file and, where known, the line.",
                              file_bases);
  Py_DECREF(file_bases);
  m.attr("Error") = nb::borrow(g_error);
  m.attr("InputError") = nb::borrow(g_input_error);
  m.attr("FileError") = nb::borrow(g_file_error);

  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const Error& e) {
      Raise(e);
    }
  });
}

}  // namespace nusselt::python
