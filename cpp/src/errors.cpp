#include "bevplan/errors.hpp"

namespace bevplan {

const char* to_string(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::InvalidMap: return "InvalidMap";
    case ErrorCode::InvalidConfig: return "InvalidConfig";
    case ErrorCode::OutOfBounds: return "OutOfBounds";
    case ErrorCode::Occupied: return "Occupied";
  }
  return "Unknown";
}

}  // namespace bevplan
