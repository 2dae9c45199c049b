#include "safeplan/geometry/obstacle.hpp"

namespace safeplan {

const char* categoryName(ObstacleCategory category) {
  switch (category) {
    case ObstacleCategory::Object: return "object";
    case ObstacleCategory::HumanLimb: return "limb";
    case ObstacleCategory::HumanTorso: return "torso";
    case ObstacleCategory::HumanHead: return "head";
  }
  return "object";
}

std::optional<ObstacleCategory> categoryFromName(const std::string& name) {
  if (name == "object") return ObstacleCategory::Object;
  if (name == "limb") return ObstacleCategory::HumanLimb;
  if (name == "torso") return ObstacleCategory::HumanTorso;
  if (name == "head") return ObstacleCategory::HumanHead;
  return std::nullopt;
}

double defaultWeight(ObstacleCategory category) {
  // Paper §4.2: any set works as long as object > limb > torso > head.
  switch (category) {
    case ObstacleCategory::Object: return 1.0;
    case ObstacleCategory::HumanLimb: return 0.8;
    case ObstacleCategory::HumanTorso: return 0.6;
    case ObstacleCategory::HumanHead: return 0.5;
  }
  return 1.0;
}

}  // namespace safeplan
