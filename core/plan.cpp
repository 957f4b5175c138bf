#include "core/plan.hpp"

namespace sunroute {

std::string_view to_string(Status status) {
  switch (status) {
    case Status::ok:
      return "ok";
    case Status::no_route:
      return "no_route";
    case Status::budget_exceeded:
      return "budget_exceeded";
  }
  return "unknown";
}

}  // namespace sunroute
