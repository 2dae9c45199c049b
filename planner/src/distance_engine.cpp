#include "safeplan/distance_engine.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "fcl_shapes.hpp"
#include "safeplan/sphere_cover.hpp"
#include "safeplan/sphere_distance.hpp"

namespace safeplan {

const char* distanceModelName(DistanceModel model) {
  return model == DistanceModel::Spheres ? "spheres" : "exact";
}

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// An obstacle as the hot loop wants it: the rotation that takes root-frame vectors into
// the obstacle frame (R^T, row-major), the obstacle origin, and the shape parameters.
struct ObstacleKernel {
  ShapeType type;
  double r[9];
  double t[3];
  double a, b, c;  // box: half extents; sphere: radius; cylinder/capsule: radius, half length
};

ObstacleKernel makeKernel(const Obstacle& o) {
  ObstacleKernel k{};
  k.type = o.shape.type;
  const Eigen::Matrix3d rt = o.root_T_obstacle.linear().transpose();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) k.r[3 * i + j] = rt(i, j);
  for (int i = 0; i < 3; ++i) k.t[i] = o.root_T_obstacle.translation()[i];
  switch (o.shape.type) {
    case ShapeType::Box:
      k.a = 0.5 * o.shape.size.x(); k.b = 0.5 * o.shape.size.y(); k.c = 0.5 * o.shape.size.z();
      break;
    case ShapeType::Sphere: k.a = o.shape.radius; break;
    case ShapeType::Cylinder:
    case ShapeType::Capsule: k.a = o.shape.radius; k.b = 0.5 * o.shape.length; break;
  }
  return k;
}

// Minimum signed distance from spheres [begin, end) (root-frame centres) to one obstacle.
// One loop per shape type so that no branch or call sits inside the loop.
template <class Kernel>
inline double minOverSpheres(const double* wx, const double* wy, const double* wz, const double* rad,
                             std::size_t begin, std::size_t end, const ObstacleKernel& k, Kernel kernel) {
  double best = kInf;
  for (std::size_t i = begin; i < end; ++i) {
    const double dx = wx[i] - k.t[0], dy = wy[i] - k.t[1], dz = wz[i] - k.t[2];
    const double x = k.r[0] * dx + k.r[1] * dy + k.r[2] * dz;
    const double y = k.r[3] * dx + k.r[4] * dy + k.r[5] * dz;
    const double z = k.r[6] * dx + k.r[7] * dy + k.r[8] * dz;
    const double d = kernel(x, y, z, rad[i], k);
    best = d < best ? d : best;
  }
  return best;
}

}  // namespace

struct DistanceEngine::Impl {
  // Spheres model: all spheres of all link slots, structure of arrays, link frame.
  std::vector<double> lx, ly, lz, radius;
  std::vector<std::size_t> slot_begin;  // slot s owns spheres [slot_begin[s], slot_begin[s+1])
  std::vector<ObstacleKernel> kernels;

  // Exact model: one FCL geometry per primitive of every link with geometry.
  struct Primitive {
    int link;
    Eigen::Isometry3d link_T_shape;
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    double bounding_radius;
  };
  std::vector<Primitive> primitives;
  std::vector<std::size_t> link_prim_begin, link_prim_end;  // per link index
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> obstacle_geometry;
};

struct DistanceWorkspace::Data {
  std::vector<double> wx, wy, wz;
  std::vector<fcl::CollisionObjectd> primitives;  // per Impl::primitives, root frame
  std::vector<fcl::CollisionObjectd> obstacles;
  std::vector<Eigen::Vector3d> primitive_centre;  // root frame
};

DistanceEngine::DistanceEngine(const RobotModel& model, const JointGroup& group, std::vector<Obstacle> obstacles,
                               const std::vector<SelfCollisionExemption>& exemptions, DistanceEngineOptions options)
    : model_(model), group_(group), obstacles_(std::move(obstacles)), options_(std::move(options)),
      impl_(std::make_unique<Impl>()) {
  if (!(options_.sphere_tolerance > 0.0) || !std::isfinite(options_.sphere_tolerance)) {
    throw std::invalid_argument("sphere tolerance must be a positive number of metres");
  }
  const auto& links = model.links();
  for (int li : group.movingLinks()) {
    if (!links[static_cast<std::size_t>(li)].collisions.empty()) link_slots_.push_back(li);
  }
  std::vector<bool> moves(links.size());
  for (std::size_t i = 0; i < links.size(); ++i) moves[i] = group.moves(static_cast<int>(i));
  self_pairs_ = safeplan::selfCollisionPairs(model, moves, exemptions);

  Impl& im = *impl_;
  for (int li : link_slots_) {
    im.slot_begin.push_back(im.lx.size());
    for (const CollisionPrimitive& prim : links[static_cast<std::size_t>(li)].collisions) {
      for (const LocalSphere& s : coverWithSpheres(prim.shape, options_.sphere_tolerance)) {
        const Eigen::Vector3d c = prim.link_T_shape * s.center;
        im.lx.push_back(c.x());
        im.ly.push_back(c.y());
        im.lz.push_back(c.z());
        im.radius.push_back(s.radius);
      }
    }
  }
  im.slot_begin.push_back(im.lx.size());
  for (const Obstacle& o : obstacles_) {
    im.kernels.push_back(makeKernel(o));
    im.obstacle_geometry.push_back(makeFclGeometry(o.shape));
  }
  im.link_prim_begin.assign(links.size(), 0);
  im.link_prim_end.assign(links.size(), 0);
  for (std::size_t li = 0; li < links.size(); ++li) {
    im.link_prim_begin[li] = im.primitives.size();
    for (const CollisionPrimitive& prim : links[li].collisions) {
      im.primitives.push_back({static_cast<int>(li), prim.link_T_shape, makeFclGeometry(prim.shape),
                               prim.shape.boundingRadius()});
    }
    im.link_prim_end[li] = im.primitives.size();
  }
}

DistanceEngine::~DistanceEngine() = default;

std::size_t DistanceEngine::sphereCount() const { return impl_->lx.size(); }

std::unique_ptr<DistanceWorkspace> DistanceEngine::makeWorkspace() const {
  return std::make_unique<DistanceWorkspace>(*this);
}

DistanceWorkspace::DistanceWorkspace(const DistanceEngine& engine)
    : kinematics_(engine.model(), engine.group(), engine.referenceConfiguration()), data_(std::make_unique<Data>()) {
  const auto& im = *engine.impl_;
  data_->wx.resize(im.lx.size());
  data_->wy.resize(im.lx.size());
  data_->wz.resize(im.lx.size());
  data_->primitives.reserve(im.primitives.size());
  for (const auto& p : im.primitives) data_->primitives.emplace_back(p.geometry);
  data_->primitive_centre.resize(im.primitives.size());
  data_->obstacles.reserve(engine.obstacles().size());
  for (std::size_t o = 0; o < engine.obstacles().size(); ++o) {
    data_->obstacles.emplace_back(im.obstacle_geometry[o], engine.obstacles()[o].root_T_obstacle);
  }
}

DistanceWorkspace::~DistanceWorkspace() = default;

namespace {
void placePrimitives(const DistanceEngine::Impl& im, const GroupKinematics& fk, DistanceWorkspace::Data& d,
                     const std::vector<int>& links) {
  for (int li : links) {
    for (std::size_t p = im.link_prim_begin[static_cast<std::size_t>(li)]; p < im.link_prim_end[static_cast<std::size_t>(li)]; ++p) {
      const Eigen::Isometry3d pose = fk.rootTLink(li) * im.primitives[p].link_T_shape;
      d.primitives[p].setTransform(pose);
      d.primitive_centre[p] = pose.translation();
    }
  }
}
}  // namespace

void DistanceEngine::obstacleDistances(const double* q, DistanceModel model, DistanceWorkspace& ws,
                                       DistanceReport& report) const {
  const Impl& im = *impl_;
  GroupKinematics& fk = ws.kinematics();
  fk.setConfiguration(q);
  DistanceWorkspace::Data& d = ws.data();
  const std::size_t n_obs = obstacles_.size();
  const std::size_t n_slots = link_slots_.size();
  report.obstacle_count = n_obs;
  report.pair_distance.resize(n_slots * n_obs);

  if (model == DistanceModel::Spheres) {
    // Sphere centres into the root frame, one link transform per slot.
    for (std::size_t s = 0; s < n_slots; ++s) {
      const Eigen::Isometry3d& t = fk.rootTLink(link_slots_[s]);
      const Eigen::Matrix3d& r = t.linear();
      const Eigen::Vector3d& p = t.translation();
      for (std::size_t i = im.slot_begin[s]; i < im.slot_begin[s + 1]; ++i) {
        d.wx[i] = r(0, 0) * im.lx[i] + r(0, 1) * im.ly[i] + r(0, 2) * im.lz[i] + p.x();
        d.wy[i] = r(1, 0) * im.lx[i] + r(1, 1) * im.ly[i] + r(1, 2) * im.lz[i] + p.y();
        d.wz[i] = r(2, 0) * im.lx[i] + r(2, 1) * im.ly[i] + r(2, 2) * im.lz[i] + p.z();
      }
    }
    const double* wx = d.wx.data();
    const double* wy = d.wy.data();
    const double* wz = d.wz.data();
    const double* rad = im.radius.data();
    for (std::size_t o = 0; o < n_obs; ++o) {
      const ObstacleKernel& k = im.kernels[o];
      for (std::size_t s = 0; s < n_slots; ++s) {
        const std::size_t b = im.slot_begin[s], e = im.slot_begin[s + 1];
        double m = kInf;
        switch (k.type) {
          case ShapeType::Box:
            m = minOverSpheres(wx, wy, wz, rad, b, e, k, [](double x, double y, double z, double r, const ObstacleKernel& kk) {
              return sphere_distance::toBox(x, y, z, r, kk.a, kk.b, kk.c);
            });
            break;
          case ShapeType::Sphere:
            m = minOverSpheres(wx, wy, wz, rad, b, e, k, [](double x, double y, double z, double r, const ObstacleKernel& kk) {
              return sphere_distance::toSphere(x, y, z, r, kk.a);
            });
            break;
          case ShapeType::Cylinder:
            m = minOverSpheres(wx, wy, wz, rad, b, e, k, [](double x, double y, double z, double r, const ObstacleKernel& kk) {
              return sphere_distance::toCylinder(x, y, z, r, kk.a, kk.b);
            });
            break;
          case ShapeType::Capsule:
            m = minOverSpheres(wx, wy, wz, rad, b, e, k, [](double x, double y, double z, double r, const ObstacleKernel& kk) {
              return sphere_distance::toCapsule(x, y, z, r, kk.a, kk.b);
            });
            break;
        }
        report.pair_distance[s * n_obs + o] = m;
      }
    }
  } else {
    placePrimitives(im, fk, d, link_slots_);
    for (std::size_t s = 0; s < n_slots; ++s) {
      const auto li = static_cast<std::size_t>(link_slots_[s]);
      for (std::size_t o = 0; o < n_obs; ++o) {
        double m = kInf;
        for (std::size_t p = im.link_prim_begin[li]; p < im.link_prim_end[li]; ++p) {
          m = std::min(m, fclSignedDistance(d.primitives[p], d.obstacles[o]));
        }
        report.pair_distance[s * n_obs + o] = m;
      }
    }
  }

  report.min_distance = kInf;
  report.closest_link_slot = -1;
  report.closest_obstacle = -1;
  for (std::size_t i = 0; i < report.pair_distance.size(); ++i) {
    if (report.pair_distance[i] < report.min_distance) {
      report.min_distance = report.pair_distance[i];
      report.closest_link_slot = static_cast<int>(i / n_obs);
      report.closest_obstacle = static_cast<int>(i % n_obs);
    }
  }
  report.in_collision = report.min_distance <= 0.0;
}

bool DistanceEngine::selfCollision(const double* q, DistanceWorkspace& ws, std::pair<int, int>* colliding_pair) const {
  const Impl& im = *impl_;
  GroupKinematics& fk = ws.kinematics();
  fk.setConfiguration(q);
  DistanceWorkspace::Data& d = ws.data();
  // Place every primitive (static ones too: cheap, and it keeps the workspace stateless).
  for (std::size_t p = 0; p < im.primitives.size(); ++p) {
    const Eigen::Isometry3d pose = fk.rootTLink(im.primitives[p].link) * im.primitives[p].link_T_shape;
    d.primitives[p].setTransform(pose);
    d.primitive_centre[p] = pose.translation();
  }
  for (const auto& [a, b] : self_pairs_) {
    for (std::size_t pa = im.link_prim_begin[static_cast<std::size_t>(a)]; pa < im.link_prim_end[static_cast<std::size_t>(a)]; ++pa) {
      for (std::size_t pb = im.link_prim_begin[static_cast<std::size_t>(b)]; pb < im.link_prim_end[static_cast<std::size_t>(b)]; ++pb) {
        // Bounding spheres screen out the far pairs; FCL decides the rest exactly.
        const double reach = im.primitives[pa].bounding_radius + im.primitives[pb].bounding_radius;
        if ((d.primitive_centre[pa] - d.primitive_centre[pb]).squaredNorm() > reach * reach) continue;
        if (fclCollide(d.primitives[pa], d.primitives[pb])) {
          if (colliding_pair) *colliding_pair = {a, b};
          return true;
        }
      }
    }
  }
  if (colliding_pair) *colliding_pair = {-1, -1};
  return false;
}

void DistanceEngine::evaluate(const double* q, DistanceModel model, DistanceWorkspace& ws, DistanceReport& report) const {
  obstacleDistances(q, model, ws, report);
  report.self_collision = selfCollision(q, ws, &report.self_collision_pair);
}

}  // namespace safeplan
