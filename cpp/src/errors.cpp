#include "bevplan/errors.hpp"

#include <cstdio>

namespace bevplan {

const char* to_string(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::InvalidMap:
      return "InvalidMap";
    case ErrorCode::InvalidConfig:
      return "InvalidConfig";
    case ErrorCode::OutOfBounds:
      return "OutOfBounds";
    case ErrorCode::Occupied:
      return "Occupied";
    case ErrorCode::InvalidArray:
      return "InvalidArray";
  }
  return "Unknown";
}

std::string shown(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

}  // namespace bevplan
