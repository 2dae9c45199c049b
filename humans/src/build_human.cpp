// The parametric person: capsules and a sphere around the skeleton.
#include <string>
#include <utility>
#include <vector>

#include "safeplan/humans/anthropometry.hpp"
#include "safeplan/humans/human_model.hpp"
#include "safeplan/humans/skeleton.hpp"

namespace safeplan::humans {
namespace {

namespace a = anthropometry;

Obstacle part(const std::string& human, const char* name, ObstacleCategory category, const Shape& shape,
              const Eigen::Isometry3d& pose) {
  Obstacle o;
  o.name = human + "/" + name;
  o.category = category;
  o.weight = defaultWeight(category);
  o.shape = shape;
  o.root_T_obstacle = pose;
  return o;
}

// A capsule whose segment (caps excluded) runs from `from` to `to`: shapes.hpp puts its axis
// on the local z, centred at the origin.
Obstacle limb(const std::string& human, const char* name, double radius, const Eigen::Vector3d& from,
              const Eigen::Vector3d& to) {
  const Eigen::Vector3d axis = to - from;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = 0.5 * (from + to);
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  return part(human, name, ObstacleCategory::HumanLimb, Shape::capsule(radius, axis.norm()), pose);
}

// The lower arm ends one radius short of the fingertip, so that its round cap, not its
// segment, ends at the fingertip.
Obstacle lowerArm(const std::string& human, const char* name, double radius, const ArmJoints& arm) {
  const Eigen::Vector3d direction = (arm.fingertip - arm.elbow).normalized();
  return limb(human, name, radius, arm.elbow, arm.fingertip - radius * direction);
}

}  // namespace

HumanModel buildHuman(const HumanParameters& p) {
  const Skeleton s = skeletonOf(p);  // validates p
  const double H = p.height;
  const std::string& n = p.name;
  std::vector<Obstacle> parts;
  parts.reserve(10);

  parts.push_back(part(n, "head", ObstacleCategory::HumanHead, Shape::sphere(a::kHeadRadius * H), s.root_T_head));

  // Torso: the segment starts at the hips and stops one radius below the chin, so the round
  // top closes at the chin and meets the head sphere without entering it. That covers the
  // neck and, at shoulder height, still spans 0.085 H either side of the midline (the cap's
  // width there), where the upper arms take over.
  const double torso_radius = a::kTorsoRadius * H;
  Eigen::Isometry3d torso = s.root_T_body;
  const double torso_bottom = a::kHipHeight * H;
  const double torso_top = a::kChinHeight * H - torso_radius;
  torso.translate(Eigen::Vector3d(0.0, 0.0, 0.5 * (torso_bottom + torso_top)));
  parts.push_back(
      part(n, "torso", ObstacleCategory::HumanTorso, Shape::capsule(torso_radius, torso_top - torso_bottom), torso));

  parts.push_back(limb(n, "left_upper_arm", a::kUpperArmRadius * H, s.left_arm.shoulder, s.left_arm.elbow));
  parts.push_back(lowerArm(n, "left_lower_arm", a::kLowerArmRadius * H, s.left_arm));
  parts.push_back(limb(n, "right_upper_arm", a::kUpperArmRadius * H, s.right_arm.shoulder, s.right_arm.elbow));
  parts.push_back(lowerArm(n, "right_lower_arm", a::kLowerArmRadius * H, s.right_arm));
  parts.push_back(limb(n, "left_upper_leg", a::kUpperLegRadius * H, s.left_leg.hip, s.left_leg.knee));
  parts.push_back(limb(n, "left_lower_leg", a::kLowerLegRadius * H, s.left_leg.knee, s.left_leg.ankle));
  parts.push_back(limb(n, "right_upper_leg", a::kUpperLegRadius * H, s.right_leg.hip, s.right_leg.knee));
  parts.push_back(limb(n, "right_lower_leg", a::kLowerLegRadius * H, s.right_leg.knee, s.right_leg.ankle));

  return HumanModel(n, std::move(parts), s.root_T_head, p.frame);
}

}  // namespace safeplan::humans
