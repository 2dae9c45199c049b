#pragma once
// The joint positions of a posed person (the stick figure the parts are built around).
#include <Eigen/Geometry>

#include "safeplan/humans/human_parameters.hpp"

namespace safeplan::humans {

/// Points of one arm or leg, root frame [m].
struct ArmJoints {
  Eigen::Vector3d shoulder, elbow, wrist, fingertip;
};
struct LegJoints {
  Eigen::Vector3d hip, knee, ankle;
};

/// Every landmark in the root frame (HumanParameters::frame).
struct Skeleton {
  Eigen::Isometry3d root_T_body = Eigen::Isometry3d::Identity();  ///< body frame: feet, heading
  Eigen::Isometry3d root_T_head = Eigen::Isometry3d::Identity();  ///< at the head centre; +x is the gaze
  Eigen::Vector3d pelvis = Eigen::Vector3d::Zero();  ///< midpoint between the hips
  ArmJoints left_arm, right_arm;
  LegJoints left_leg, right_leg;
};

/// Places the landmarks of anthropometry.hpp and poses them as ArmPosture and HumanPosture
/// describe. Validates `parameters` first (std::invalid_argument).
Skeleton skeletonOf(const HumanParameters& parameters);

}  // namespace safeplan::humans
