#include "bevplan/plan_result.hpp"

namespace bevplan {

const char* to_string(Status status) noexcept {
  switch (status) {
    case Status::Success:
      return "Success";
    case Status::NoPath:
      return "NoPath";
    case Status::Timeout:
      return "Timeout";
    case Status::Cancelled:
      return "Cancelled";
  }
  return "Unknown";
}

}  // namespace bevplan
