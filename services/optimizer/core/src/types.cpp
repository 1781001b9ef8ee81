#include "mmeloc/optimizer/types.hpp"

namespace mmeloc::optimizer {

std::string_view to_string(Status s) {
  switch (s) {
    case Status::Initialising:
      return "Initialising";
    case Status::Tracking:
      return "Tracking";
    case Status::DegradedNoRadar:
      return "DegradedNoRadar";
    case Status::DegradedNoEvents:
      return "DegradedNoEvents";
    case Status::Degraded:
      return "Degraded";
    case Status::Lost:
      return "Lost";
  }
  return "?";
}

}  // namespace mmeloc::optimizer
