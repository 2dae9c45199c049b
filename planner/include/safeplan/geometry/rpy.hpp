#pragma once
// Roll, pitch and yaw as URDF reads them (fixed axes: R = Rz(yaw) * Ry(pitch) * Rx(roll)),
// for every file and option that gives a rotation as rpy: scene poses, pose goals, `safeplan ik`.
#include <Eigen/Geometry>

namespace safeplan {

/// The rotation of rpy = (roll, pitch, yaw) [rad].
inline Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace safeplan
