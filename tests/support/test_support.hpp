#pragma once
// Shared helpers for the tests: paths of the shipped files and seeded random inputs.
#include <iomanip>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "safeplan/model/joint_group.hpp"
#include "safeplan/geometry/obstacle.hpp"
#include "safeplan/model/robot_model.hpp"
#include "safeplan/model/self_collision.hpp"

namespace safeplan::test {

/// True in the AddressSanitizer and ThreadSanitizer builds (GCC's macros). Their runs check
/// memory and threads along the code paths; the counts that prove a property (10,000 random
/// configurations and the like) are the Release run's, so a few heavy loops take a tenth of
/// their samples there (sanitizerScaled()). It kept CI's ASan step near 20 minutes.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitizerBuild = true;
#else
constexpr bool kSanitizerBuild = false;
#endif
constexpr int sanitizerScaled(int samples) { return kSanitizerBuild ? (samples + 9) / 10 : samples; }

inline std::string sourcePath(const std::string& relative) { return std::string(SAFEPLAN_SOURCE_DIR) + "/" + relative; }
/// q as a JSON array of full-precision numbers: a row of a PATH.json the tests write.
inline std::string jsonRow(const Eigen::VectorXd& q) {
  std::ostringstream out;
  out << std::setprecision(17) << "[";
  for (Eigen::Index i = 0; i < q.size(); ++i) out << (i ? "," : "") << q[i];
  out << "]";
  return out.str();
}
inline std::string baxterUrdf() { return sourcePath("scenarios/robots/baxter/baxter.urdf"); }
inline std::string baxterExemptions() { return sourcePath("scenarios/robots/baxter/baxter.self_collision.yaml"); }

/// The project's Baxter with its right-arm group and its self-collision exemptions.
struct BaxterRightArm {
  RobotModel model = RobotModel::fromUrdfFile(baxterUrdf());
  JointGroup group{model, "base", {"right_gripper"}};
  std::vector<SelfCollisionExemption> exemptions = loadSelfCollisionExemptions(baxterExemptions(), model);
};

inline Eigen::VectorXd randomConfiguration(const JointGroup& group, std::mt19937_64& rng) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(group.dof()));
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    std::uniform_real_distribution<double> u(group.lowerLimits()[i], group.upperLimits()[i]);
    q[i] = u(rng);
  }
  return q;
}

inline Eigen::Isometry3d randomPose(std::mt19937_64& rng, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) t.translation()[i] = lo[i] + (hi[i] - lo[i]) * u(rng);
  Eigen::Quaterniond q(Eigen::Vector4d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5));
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

/// Random boxes, spheres, cylinders and capsules in the right arm's workspace (root frame).
inline std::vector<Obstacle> randomObstacles(std::mt19937_64& rng, int count) {
  std::uniform_real_distribution<double> size(0.02, 0.30);
  std::uniform_int_distribution<int> kind(0, 3);
  std::vector<Obstacle> out;
  for (int i = 0; i < count; ++i) {
    Obstacle o;
    o.name = "obstacle_" + std::to_string(i);
    switch (kind(rng)) {
      case 0: o.shape = Shape::box(Eigen::Vector3d(size(rng), size(rng), size(rng))); break;
      case 1: o.shape = Shape::sphere(0.5 * size(rng)); break;
      case 2: o.shape = Shape::cylinder(0.5 * size(rng), 2.0 * size(rng)); break;
      default: o.shape = Shape::capsule(0.5 * size(rng), 2.0 * size(rng)); break;
    }
    o.root_T_obstacle = randomPose(rng, Eigen::Vector3d(-0.2, -1.3, -0.5), Eigen::Vector3d(1.3, 0.3, 1.0));
    out.push_back(o);
  }
  return out;
}

}  // namespace safeplan::test
