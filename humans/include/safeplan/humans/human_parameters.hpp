#pragma once
// The few numbers that place and pose one person (issue 3).
//
// Frames. Every position is in the robot's root frame, named by `frame` ("base" for Baxter:
// x forward, y left, z up); the floor is the plane z = floor_z (-0.92 m for Baxter). The
// person's *body frame* has its origin on the floor between the feet, x the direction the
// body faces, y to the person's left, z up; `heading` turns it about +z from the root frame.
//
// Angles are in radians. With every angle 0 the person stands upright facing the heading,
// arms hanging straight down, looking straight ahead (horizontally).
#include <numbers>
#include <string>

#include <Eigen/Core>

namespace safeplan::humans {

/// One arm's posture, in the body frame. The arm is built as
///   upper arm direction  = R_flexion(shoulder_flexion) * R_abduction(shoulder_abduction) * (-z)
///   forearm direction    = that rotation * R_flexion(elbow_flexion) * (-z)
/// where R_flexion turns about the body's lateral axis (forward positive) and R_abduction about
/// its forward axis (away from the body positive, for either arm). Abduction acts first, so
/// with shoulder_flexion = pi/2 the abduction swings the horizontal arm outwards.
struct ArmPosture {
  double shoulder_flexion = 0.0;    ///< arm raised forward; pi/2 = horizontal, forward. [-pi/3, pi]
  double shoulder_abduction = 0.0;  ///< arm raised sideways, away from the body. [-pi/6, pi]
  double elbow_flexion = 0.0;       ///< forearm bent forward from the upper arm. [0, 5 pi/6]
};

/// What changes over time: where the person stands and how the body is posed.
struct HumanPosture {
  Eigen::Vector2d feet = Eigen::Vector2d::Zero();  ///< (x, y) of the body frame's origin, root frame [m]
  double heading = 0.0;     ///< about +z; 0 = facing the root frame's +x. Any finite value.
  ArmPosture left_arm;
  ArmPosture right_arm;
  double head_yaw = 0.0;    ///< about the torso's +z, positive turns the head to the left. [-pi/2, pi/2]
  double head_pitch = 0.0;  ///< about the head's lateral axis, POSITIVE LOOKS DOWN. [-pi/2, pi/2]
};

/// One person. A plain value; validate() (called by buildHuman and Timeline) checks it.
struct HumanParameters {
  std::string name = "human";  ///< non-empty, no '/': the parts are named "<name>/<part>"
  std::string frame = "base";  ///< the robot root frame every position is expressed in
  double floor_z = -0.92;      ///< height of the floor in the root frame [m]
  double height = 1.75;        ///< standing height H [m], in [1.0, 2.2]
  HumanPosture posture;
};

/// Limits checked by validate(). Joint ranges are the normal active ranges of motion
/// (shoulder flexion 180 deg, extension 60 deg, abduction 180 deg, elbow flexion 150 deg);
/// adduction is stopped at 30 deg, where the arm meets the torso. The head turns at most a
/// quarter turn either way: a person looking further round is modelled with the heading.
namespace limits {
inline constexpr double kPi = std::numbers::pi;
inline constexpr double kMinHeight = 1.0, kMaxHeight = 2.2;
inline constexpr double kMinShoulderFlexion = -kPi / 3.0, kMaxShoulderFlexion = kPi;
inline constexpr double kMinShoulderAbduction = -kPi / 6.0, kMaxShoulderAbduction = kPi;
inline constexpr double kMinElbowFlexion = 0.0, kMaxElbowFlexion = 5.0 * kPi / 6.0;
inline constexpr double kMaxHeadYaw = kPi / 2.0;    ///< symmetric: [-kMaxHeadYaw, kMaxHeadYaw]
inline constexpr double kMaxHeadPitch = kPi / 2.0;  ///< symmetric
}  // namespace limits

/// Throws std::invalid_argument naming the person and the field when a value is not finite
/// or out of its range, or the name is empty or contains '/'.
void validate(const HumanParameters& parameters);

}  // namespace safeplan::humans
