#pragma once
// An independent check of planned paths (issue 13): it shares no code with what it checks.
// Its own kinematics (the URDF read by urdfdom, not RobotModel; each link's pose composed
// here from the joints' origins and axes) and closed-form distances of spheres and capsules
// to the arm's solid cylinders and boxes (not the distance engine, not FCL, not the sphere
// covers). The distances:
//  - point to a solid cylinder (radius r, half-length h, axis z): in the (rho, z) half-plane
//    the cylinder is the rectangle [0, r] x [-h, h], so with a = rho - r and b = |z| - h the
//    signed distance is |max((a, b), 0)| + min(max(a, b), 0);
//  - point to a box (half extents e): with d = |p| - e componentwise, |max(d, 0)| +
//    min(max(d), 0);
//  - a sphere: the centre's distance minus its radius;
//  - a capsule: the least distance of its axis's points minus its radius. The signed distance
//    to a convex solid is a convex function of the point, so along the axis it has one
//    minimum, found by golden-section search to 1e-15 of the axis.
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace safeplan::test::independent {

/// A collision solid of a link, in the link's frame.
struct Solid {
  enum class Kind { Cylinder, Box } kind = Kind::Box;
  std::string link;
  Eigen::Isometry3d link_T_solid = Eigen::Isometry3d::Identity();
  double radius = 0.0, half_length = 0.0;       // cylinder (axis z)
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // box
  double bounding_radius = 0.0;  ///< of the ball round the solid's origin that holds it
};

inline double pointToSolid(const Solid& s, const Eigen::Vector3d& p_solid) {
  if (s.kind == Solid::Kind::Cylinder) {
    const double a = std::hypot(p_solid.x(), p_solid.y()) - s.radius;
    const double b = std::abs(p_solid.z()) - s.half_length;
    return std::hypot(std::max(a, 0.0), std::max(b, 0.0)) + std::min(std::max(a, b), 0.0);
  }
  const Eigen::Vector3d d = p_solid.cwiseAbs() - s.half_extents;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

/// Signed distance of a sphere (centre c, radius r; root frame) to a solid at root_T_solid.
inline double sphereToSolid(const Solid& s, const Eigen::Isometry3d& root_T_solid, const Eigen::Vector3d& c, double r) {
  return pointToSolid(s, root_T_solid.inverse() * c) - r;
}

/// Signed distance of a capsule (axis from a to b, radius r; root frame) to a solid.
inline double capsuleToSolid(const Solid& s, const Eigen::Isometry3d& root_T_solid, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, double r) {
  const Eigen::Isometry3d solid_T_root = root_T_solid.inverse();
  const Eigen::Vector3d pa = solid_T_root * a, pb = solid_T_root * b;
  const auto f = [&](double t) { return pointToSolid(s, pa + t * (pb - pa)); };
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = 0.0, hi = 1.0;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  while (hi - lo > 1e-15) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = f(x2);
    }
  }
  return std::min({f(0.0), f(1.0), f(0.5 * (lo + hi))}) - r;
}

inline Eigen::Isometry3d isometryOf(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return t;
}

/// The robot as this check sees it: every link's pose from joint values by name, and the
/// solids (cylinders and boxes) of the links that the given joints move.
class Arm {
 public:
  /// `moving`: the joints a path moves (its joint_names); `fixed`: values of other joints
  /// (missing ones are 0).
  Arm(const std::string& urdf_path, std::vector<std::string> moving, std::map<std::string, double> fixed)
      : model_(urdf::parseURDFFile(urdf_path)), moving_(std::move(moving)), fixed_(std::move(fixed)) {
    if (!model_) throw std::runtime_error("urdfdom cannot read " + urdf_path);
    collect(model_->getRoot(), false);
  }

  const std::vector<Solid>& solids() const { return solids_; }

  /// Root-frame poses of solids(), in the same order, at the moving joints' values q.
  std::vector<Eigen::Isometry3d> solidPoses(const Eigen::VectorXd& q) const {
    std::map<std::string, double> values = fixed_;
    for (std::size_t i = 0; i < moving_.size(); ++i) values[moving_[i]] = q[static_cast<Eigen::Index>(i)];
    std::map<std::string, Eigen::Isometry3d> root_T_link;
    place(model_->getRoot(), Eigen::Isometry3d::Identity(), values, root_T_link);
    std::vector<Eigen::Isometry3d> poses;
    for (const Solid& s : solids_) poses.push_back(root_T_link.at(s.link) * s.link_T_solid);
    return poses;
  }

 private:
  // The solids of the links below a moving joint (depth first from the root).
  void collect(const urdf::LinkConstSharedPtr& link, bool moved) {
    if (moved) {
      for (const auto& c : link->collision_array) {
        if (!c || !c->geometry) continue;
        Solid s;
        s.link = link->name;
        s.link_T_solid = isometryOf(c->origin);
        if (c->geometry->type == urdf::Geometry::CYLINDER) {
          const auto& g = static_cast<const urdf::Cylinder&>(*c->geometry);
          s.kind = Solid::Kind::Cylinder;
          s.radius = g.radius;
          s.half_length = g.length / 2.0;
          s.bounding_radius = std::hypot(s.radius, s.half_length);
        } else if (c->geometry->type == urdf::Geometry::BOX) {
          const auto& g = static_cast<const urdf::Box&>(*c->geometry);
          s.kind = Solid::Kind::Box;
          s.half_extents = Eigen::Vector3d(g.dim.x, g.dim.y, g.dim.z) / 2.0;
          s.bounding_radius = s.half_extents.norm();
        } else {
          throw std::runtime_error("independent check: link " + link->name + " has a solid that is no cylinder or box");
        }
        solids_.push_back(s);
      }
    }
    for (const auto& child : link->child_links) {
      const bool moves = std::find(moving_.begin(), moving_.end(), child->parent_joint->name) != moving_.end();
      collect(child, moved || moves);
    }
  }

  void place(const urdf::LinkConstSharedPtr& link, const Eigen::Isometry3d& root_T_this,
             const std::map<std::string, double>& values, std::map<std::string, Eigen::Isometry3d>& out) const {
    out[link->name] = root_T_this;
    for (const auto& child : link->child_links) {
      const urdf::Joint& j = *child->parent_joint;
      const auto v = values.find(j.name);
      const double x = v == values.end() ? 0.0 : v->second;
      const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
      Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
      if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS) {
        motion.linear() = Eigen::AngleAxisd(x, axis.normalized()).toRotationMatrix();
      } else if (j.type == urdf::Joint::PRISMATIC) {
        motion.translation() = x * axis.normalized();
      }
      place(child, root_T_this * isometryOf(j.parent_to_joint_origin_transform) * motion, values, out);
    }
  }

  urdf::ModelInterfaceSharedPtr model_;
  std::vector<std::string> moving_;
  std::map<std::string, double> fixed_;
  std::vector<Solid> solids_;
};

/// An obstacle this check measures: a sphere (length 0) or a capsule (axis from a to b).
struct Round {
  std::string name;
  Eigen::Vector3d a, b;
  double radius = 0.0;
};

struct Verdict {
  double min_distance = std::numeric_limits<double>::infinity();
  std::string link, obstacle;  ///< the nearest pair
  std::size_t states = 0, pairs = 0;
};

/// The least signed distance between the arm's solids and `rounds` over `path` (joint values
/// in the arm's moving order), at states so dense that no point of the arm moves more than
/// `step` [m] between two (|dq|_1 x `reach`, every point of the arm lying within `reach` of
/// every moving joint's axis).
inline Verdict checkPath(const Arm& arm, const std::vector<Eigen::VectorXd>& path, const std::vector<Round>& rounds,
                         double step = 1e-3, double reach = 1.5) {
  Verdict v;
  // A pair whose bounding balls are farther apart than the nearest pair so far cannot be the
  // nearest: skipped (the distance of the solid's origin to the obstacle's axis, less both
  // radii, bounds the pair's distance from below).
  auto axisDistance = [](const Eigen::Vector3d& p, const Round& r) {
    const Eigen::Vector3d ab = r.b - r.a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - r.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (p - (r.a + t * ab)).norm();
  };
  auto at = [&](const Eigen::VectorXd& q) {
    ++v.states;
    const std::vector<Eigen::Isometry3d> poses = arm.solidPoses(q);
    for (std::size_t s = 0; s < poses.size(); ++s) {
      for (const Round& r : rounds) {
        ++v.pairs;
        const double bound = axisDistance(poses[s].translation(), r) - arm.solids()[s].bounding_radius - r.radius;
        if (bound >= v.min_distance) continue;
        const double d = (r.a - r.b).norm() == 0.0 ? sphereToSolid(arm.solids()[s], poses[s], r.a, r.radius)
                                                   : capsuleToSolid(arm.solids()[s], poses[s], r.a, r.b, r.radius);
        if (d < v.min_distance) {
          v.min_distance = d;
          v.link = arm.solids()[s].link;
          v.obstacle = r.name;
        }
      }
    }
  };
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::VectorXd& a = path[i];
    const Eigen::VectorXd& b = path[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).lpNorm<1>() * reach / step)));
    for (int k = 0; k <= n; ++k) at(a + (b - a) * (static_cast<double>(k) / n));
  }
  if (path.size() == 1) at(path.front());
  return v;
}

}  // namespace safeplan::test::independent
