#pragma once
// Joint configurations given by name ("right_s0=0.1,right_e1=1.2"), checked against a
// robot's joints and limits.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "safeplan/model/joint_group.hpp"
#include "safeplan/model/robot_model.hpp"

namespace safeplan {

/// Parses "NAME=VALUE[,NAME=VALUE...]" (values in radians or metres). An empty text gives
/// no assignment. Throws InputError with `source`/`field` for malformed text or a name
/// given twice.
std::vector<std::pair<std::string, double>> parseJointAssignments(const std::string& text,
                                                                  const std::string& source,
                                                                  const std::string& field);

/// Values for every RobotModel::joints() entry: the named ones as given, the others 0.
/// Throws InputError for an unknown joint or a value outside the joint's limits; the
/// message names `model.source()`, the joint and the limits.
Eigen::VectorXd modelConfiguration(const RobotModel& model,
                                   const std::vector<std::pair<std::string, double>>& assignments,
                                   const std::string& field);

/// The group's part of a full model configuration, in group order.
Eigen::VectorXd groupConfiguration(const JointGroup& group, const Eigen::VectorXd& model_values);

/// Eq. 5, the straight joint-space segment: out = (1 - t) qa + t qb, computed as
/// qa + t (qb - qa) (exactly qa at t = 0), `dof` values. The one interpolation of segments.
inline void interpolate(const double* qa, const double* qb, double t, std::size_t dof, double* out) {
  for (std::size_t j = 0; j < dof; ++j) out[j] = qa[j] + t * (qb[j] - qa[j]);
}

}  // namespace safeplan
