// robust/src/error.cc
#include "nusselt/robust/error.h"

namespace nusselt {

const char* ErrorCodeName(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::kNonFiniteInput:
      return "non-finite-input";
    case ErrorCode::kPrecondition:
      return "precondition";
    case ErrorCode::kDegenerateInput:
      return "degenerate-input";
    case ErrorCode::kBadFile:
      return "bad-file";
    case ErrorCode::kBadOption:
      return "bad-option";
  }
  return "unknown";
}

Error::Error(ErrorCode code, const std::string& message)
    : std::runtime_error(std::string(ErrorCodeName(code)) + ": " + message), code_(code) {}

}  // namespace nusselt
