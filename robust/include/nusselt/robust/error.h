// nusselt/robust/error.h — the one error type nusselt throws for bad input.
//
// Every layer reports bad input (non-finite coordinates, violated preconditions, unreadable or
// malformed files, unknown options) by throwing nusselt::Error with a code and a message that
// names what was wrong and, for files, where. Degenerate but valid geometry (coplanar points,
// shared vertices, zero-area polygons) is never an error: predicates answer Sign::Zero for it.
#pragma once

#include <stdexcept>
#include <string>

namespace nusselt {

enum class ErrorCode {
  kNonFiniteInput,   // a coordinate is NaN or infinite
  kPrecondition,     // a documented precondition of a function does not hold
  kDegenerateInput,  // input that a function cannot give a meaning to (e.g. a zero-length normal)
  kBadFile,          // a file is missing, unreadable or malformed (message names file and line)
  kBadOption,        // an unknown or malformed command-line option or setting
};

// Short stable name of a code ("non-finite-input", ...), for messages and JSON.
const char* ErrorCodeName(ErrorCode code) noexcept;

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message);
  ErrorCode code() const noexcept { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace nusselt
