#include "safeplan/humans/human_model.hpp"
#include "safeplan/base/error.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace safeplan::humans {
namespace {

// A gaze read from a sheared or reflected matrix would not be a unit vector, or would be a
// mirror image; 1e-6 allows for poses that went through float or a quaternion round trip.
bool isRotation(const Eigen::Matrix3d& r) {
  return r.allFinite() && (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         r.determinant() > 0.0;
}

}  // namespace

HumanModel::HumanModel(std::string name, std::vector<Obstacle> parts, const Eigen::Isometry3d& root_T_head,
                       std::string frame)
    : name_(std::move(name)), frame_(std::move(frame)), parts_(std::move(parts)), root_T_head_(root_T_head) {
  if (name_.empty()) throw std::invalid_argument("human: the name must not be empty");
  const std::string who = "human '" + name_ + "': ";
  if (frame_.empty()) throw std::invalid_argument(who + "the frame must not be empty");
  if (!root_T_head_.translation().allFinite()) throw std::invalid_argument(who + "the head position must be finite");
  if (!isRotation(root_T_head_.linear())) {
    throw std::invalid_argument(who + "the head orientation must be a rotation (orthonormal, determinant +1)");
  }
  for (const Obstacle& part : parts_) {
    if (part.name.empty()) throw std::invalid_argument(who + "a part has an empty name");
    if (!(part.weight > 0.0 && part.weight <= 1.0)) {
      throw std::invalid_argument(who + "part '" + part.name + "': the weight must be in (0, 1], got " +
                                  numberText(part.weight));
    }
  }
}

}  // namespace safeplan::humans
