#include "safeplan/humans/skeleton.hpp"

#include "safeplan/humans/anthropometry.hpp"

namespace safeplan::humans {
namespace {

namespace a = anthropometry;

// Flexion turns -z towards +x: a rotation about the body's -y (its right-pointing axis).
Eigen::Matrix3d flexion(double angle) {
  return Eigen::AngleAxisd(angle, -Eigen::Vector3d::UnitY()).toRotationMatrix();
}

// Abduction turns -z away from the midline: towards +y for the left arm (a rotation about
// +x), towards -y for the right arm (about -x), so one sign convention serves both arms.
Eigen::Matrix3d abduction(double angle, double side) {
  return Eigen::AngleAxisd(angle, side * Eigen::Vector3d::UnitX()).toRotationMatrix();
}

// side = +1 left, -1 right. Everything in the body frame, then mapped to the root frame.
ArmJoints arm(const Eigen::Isometry3d& root_T_body, double H, double side, const ArmPosture& posture) {
  const Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d shoulder_rotation =
      flexion(posture.shoulder_flexion) * abduction(posture.shoulder_abduction, side);
  const Eigen::Vector3d upper = shoulder_rotation * down;
  const Eigen::Vector3d fore = shoulder_rotation * flexion(posture.elbow_flexion) * down;
  const Eigen::Vector3d shoulder(0.0, side * a::kShoulderJointOffset * H, a::kShoulderHeight * H);
  const Eigen::Vector3d elbow = shoulder + a::kUpperArmLength * H * upper;
  const Eigen::Vector3d wrist = elbow + a::kForearmLength * H * fore;
  const Eigen::Vector3d fingertip = wrist + a::kHandLength * H * fore;
  return {root_T_body * shoulder, root_T_body * elbow, root_T_body * wrist, root_T_body * fingertip};
}

// Standing legs: straight down from the hip joints.
LegJoints leg(const Eigen::Isometry3d& root_T_body, double H, double side) {
  const double y = side * a::kHipJointOffset * H;
  return {root_T_body * Eigen::Vector3d(0.0, y, a::kHipHeight * H),
          root_T_body * Eigen::Vector3d(0.0, y, a::kKneeHeight * H),
          root_T_body * Eigen::Vector3d(0.0, y, a::kAnkleHeight * H)};
}

}  // namespace

Skeleton skeletonOf(const HumanParameters& p) {
  validate(p);
  const double H = p.height;
  const HumanPosture& posture = p.posture;
  Skeleton s;
  s.root_T_body.translation() = Eigen::Vector3d(posture.feet.x(), posture.feet.y(), p.floor_z);
  s.root_T_body.linear() = Eigen::AngleAxisd(posture.heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();

  // The head turns about its own centre (the sphere does not move, only the gaze does).
  // Yaw about the torso's z, then pitch about the turned head's y: a rotation about +y turns
  // +x towards -z, so a positive pitch looks down.
  s.root_T_head.translation() = s.root_T_body * Eigen::Vector3d(0.0, 0.0, a::kHeadCentreHeight * H);
  s.root_T_head.linear() = s.root_T_body.linear() *
                           Eigen::AngleAxisd(posture.head_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                           Eigen::AngleAxisd(posture.head_pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();

  s.pelvis = s.root_T_body * Eigen::Vector3d(0.0, 0.0, a::kHipHeight * H);
  s.left_arm = arm(s.root_T_body, H, +1.0, posture.left_arm);
  s.right_arm = arm(s.root_T_body, H, -1.0, posture.right_arm);
  s.left_leg = leg(s.root_T_body, H, +1.0);
  s.right_leg = leg(s.root_T_body, H, -1.0);
  return s;
}

}  // namespace safeplan::humans
