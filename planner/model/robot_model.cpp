#include "safeplan/model/robot_model.hpp"
#include "safeplan/base/input_file.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "safeplan/base/error.hpp"
#include "safeplan/base/utf8.hpp"
#include "mesh_shape.hpp"

namespace safeplan {
namespace {

// urdfdom reports what is wrong through console_bridge; collect it instead of letting
// it print, so the error can be one line that names the file.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

struct ScopedCapture {
  ScopedCapture() { console_bridge::useOutputHandler(&handler); }
  ~ScopedCapture() { console_bridge::restorePreviousOutputHandler(); }
  ScopedCapture(const ScopedCapture&) = delete;
  ScopedCapture& operator=(const ScopedCapture&) = delete;
  CapturingOutputHandler handler;
};

// A URDF is parsed as UTF-8 text: a NUL byte or a byte that is not UTF-8 is one error
// naming its line and column. This is not pedantry. TinyXML 2.6.2 (Debian 12's, under
// urdfdom) steps over a multi-byte character by the length its lead byte announces
// (TiXmlBase::GetChar) without looking for the string's end, so a lead byte cut short by the
// end of the text sends it reading past the end of the buffer (fuzz_urdf found it in CI as
// an ASan heap-buffer-overflow; valgrind shows the read in TiXmlElement::Parse), and one cut
// short by a quote or a NUL makes it skip that quote or NUL. Valid UTF-8 always has the bytes
// its lead byte announces, and a NUL would end TinyXML's text early, dropping the rest.
void requireUtf8Text(const std::string& xml, const std::string& source) {
  std::size_t bad = xml.find('\0');
  bad = std::min(bad, firstInvalidUtf8(xml));
  if (bad == std::string::npos) return;
  const std::size_t line_start = bad == 0 ? 0 : xml.rfind('\n', bad - 1) + 1;  // npos + 1 == 0
  const auto line = 1 + std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(bad), '\n');
  const std::string column = std::to_string(bad - line_start + 1);
  static constexpr char kHex[] = "0123456789abcdef";
  const auto b = static_cast<unsigned char>(xml[bad]);
  const std::string what = b == 0 ? std::string("a NUL byte")
                                  : std::string("byte 0x") + kHex[b >> 4] + kHex[b & 0xF] + " (not UTF-8)";
  throw InputError(source, static_cast<int>(line), "",
                   what + " at column " + column + ": a URDF is UTF-8 text");
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

// Line numbers of <link>/<joint> elements and of the <mesh> inside a link, for messages.
struct XmlLines {
  std::map<std::string, int> link_line;
  std::map<std::string, int> joint_line;
  std::map<std::string, std::vector<int>> mesh_lines;  // every collision mesh per link, in order
};

XmlLines indexLines(const TiXmlDocument& doc) {
  XmlLines lines;
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return lines;
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    const char* name = e->Attribute("name");
    if (!name) continue;
    lines.link_line[name] = e->Row();
    for (const TiXmlElement* c = e->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
      const TiXmlElement* g = c->FirstChildElement("geometry");
      const TiXmlElement* m = g ? g->FirstChildElement("mesh") : nullptr;
      if (m) lines.mesh_lines[name].push_back(m->Row());
    }
  }
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    if (const char* name = e->Attribute("name")) lines.joint_line[name] = e->Row();
  }
  return lines;
}

// The line index is for error messages only, and building it takes a parse of the XML of
// its own (urdfdom parses the text itself and keeps no line numbers): it is built on the
// first error that names a line, so a good URDF is parsed once (issue 11: loading a
// scenario is part of every `safeplan plan`'s start).
class LazyLines {
 public:
  explicit LazyLines(const std::string& xml) : xml_(xml) {}
  const XmlLines& get() {
    if (!lines_) {
      TiXmlDocument doc;
      doc.Parse(xml_.c_str());
      lines_ = indexLines(doc);
    }
    return *lines_;
  }

 private:
  const std::string& xml_;
  std::optional<XmlLines> lines_;
};

int lineOf(const std::map<std::string, int>& m, const std::string& key) {
  const auto it = m.find(key);
  return it == m.end() ? 0 : it->second;
}

Shape toShape(const urdf::Geometry& geometry, const std::string& source, const std::string& link, int mesh_index,
              LazyLines& lines) {
  const std::string field = "link '" + link + "' collision";
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(geometry);
      return Shape::box(Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z));
    }
    case urdf::Geometry::SPHERE:
      return Shape::sphere(static_cast<const urdf::Sphere&>(geometry).radius);
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(geometry);
      return Shape::cylinder(c.radius, c.length);
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(geometry);
      const auto line = [&] {
        const auto it = lines.get().mesh_lines.find(link);
        return it != lines.get().mesh_lines.end() && mesh_index < static_cast<int>(it->second.size())
                   ? it->second[static_cast<std::size_t>(mesh_index)]
                   : lineOf(lines.get().link_line, link);
      };
      try {
        return meshShape(m.filename, Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z), source);
      } catch (const InputError& e) {  // the mesh file itself: its own name and line are in the message
        throw InputError(source, line(), field, "mesh '" + m.filename + "': " + e.what());
      } catch (const std::invalid_argument& e) {
        throw InputError(source, line(), field, "mesh '" + m.filename + "': " + e.what());
      }
    }
  }
  throw InputError(source, lineOf(lines.get().link_line, link), field, "unknown geometry type");
}

}  // namespace

RobotModel RobotModel::fromUrdfFile(const std::string& path) {
  return fromUrdfString(readInputFile(path, "the URDF file"), path);
}

RobotModel RobotModel::fromUrdfString(const std::string& xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr urdf_model;
  std::string urdf_error;
  requireUtf8Text(xml, source);  // before TinyXML sees it
  {
    ScopedCapture capture;
    urdf_model = urdf::parseURDF(xml);
    urdf_error = capture.handler.first_error;
  }
  if (!urdf_model) {
    // urdfdom parses with the same TinyXML and fails on what it cannot parse: the XML itself
    // is looked at only now, to say where it is malformed.
    TiXmlDocument doc;
    doc.Parse(xml.c_str());
    if (doc.Error()) {
      throw InputError(source, doc.ErrorRow(), "", std::string("malformed XML: ") + doc.ErrorDesc());
    }
    if (!doc.FirstChildElement("robot")) {
      throw InputError(source, 0, "robot", "no <robot> root element");
    }
    throw InputError(source, 0, "", "invalid URDF: " + (urdf_error.empty() ? "urdfdom rejected it" : urdf_error));
  }
  // urdfdom logs some errors and still returns a model: a NaN mass or inertia becomes 0 with
  // "Could not parse inertial element" (issue 13, item 21). An error is an error.
  if (!urdf_error.empty()) throw InputError(source, 0, "", "invalid URDF: " + urdf_error);
  LazyLines lines(xml);

  RobotModel model;
  model.name_ = urdf_model->getName();
  model.source_ = source;

  // Depth-first from the root gives a topological order. Children are sorted by name
  // so the order does not depend on urdfdom's map layout. An explicit stack, not recursion:
  // a 10,000-link chain overflowed the call stack (issue 13, item 6).
  auto visit = [&](const urdf::LinkConstSharedPtr& ulink, int parent) -> int {
        Link link;
        link.name = ulink->name;
        link.parent = parent;
        if (const auto& ujoint = ulink->parent_joint) {
          link.joint_name = ujoint->name;
          link.parent_T_joint = toIsometry(ujoint->parent_to_joint_origin_transform);
          const auto jline = [&] { return lineOf(lines.get().joint_line, ujoint->name); };
          const std::string jfield = "joint '" + ujoint->name + "'";
          switch (ujoint->type) {
            case urdf::Joint::FIXED: link.joint_type = JointType::Fixed; break;
            case urdf::Joint::REVOLUTE: link.joint_type = JointType::Revolute; break;
            case urdf::Joint::CONTINUOUS: link.joint_type = JointType::Continuous; break;
            case urdf::Joint::PRISMATIC: link.joint_type = JointType::Prismatic; break;
            default:
              throw InputError(source, jline(), jfield,
                               "joint type not supported (fixed, revolute, continuous, prismatic)");
          }
          if (link.joint_type != JointType::Fixed) {
            Eigen::Vector3d axis(ujoint->axis.x, ujoint->axis.y, ujoint->axis.z);
            if (!(axis.norm() > 1e-12)) throw InputError(source, jline(), jfield, "zero joint axis");
            link.axis = axis.normalized();
            Joint joint;
            joint.name = ujoint->name;
            joint.type = link.joint_type;
            joint.child_link = static_cast<int>(model.links_.size());
            if (joint.type == JointType::Continuous) {
              joint.limits.lower = -std::numeric_limits<double>::infinity();
              joint.limits.upper = std::numeric_limits<double>::infinity();
            } else {
              if (!ujoint->limits) throw InputError(source, jline(), jfield, "missing <limit>");
              joint.limits.lower = ujoint->limits->lower;
              joint.limits.upper = ujoint->limits->upper;
              if (!(joint.limits.lower <= joint.limits.upper)) {
                throw InputError(source, jline(), jfield + " limit", "lower limit above upper limit");
              }
            }
            if (ujoint->limits) {
              joint.limits.velocity = ujoint->limits->velocity;
              joint.limits.effort = ujoint->limits->effort;
            }
            if (ujoint->dynamics) joint.damping = ujoint->dynamics->damping;
            // The simulation drives these: a negative damping or a NaN made it exit 0 with
            // goal errors of tens of radians (issue 13, item 21).
            const auto nonNegative = [&](double v, const char* what) {
              if (!(v >= 0.0) || !std::isfinite(v)) {
                throw InputError(source, jline(), jfield, std::string("expected a finite ") + what + " >= 0");
              }
            };
            nonNegative(joint.limits.velocity, "velocity limit");
            nonNegative(joint.limits.effort, "effort limit");
            nonNegative(joint.damping, "damping");
            if (joint.type != JointType::Continuous &&
                !(std::isfinite(joint.limits.lower) && std::isfinite(joint.limits.upper))) {
              throw InputError(source, jline(), jfield + " limit", "expected finite lower and upper limits");
            }
            link.joint = static_cast<int>(model.joints_.size());
            model.joints_.push_back(joint);
          }
        }
        int mesh_index = 0;  // of this link's collision meshes, for the line of each
        for (const auto& ucol : ulink->collision_array) {
          if (!ucol || !ucol->geometry) continue;
          CollisionPrimitive prim;
          prim.name = ucol->name;
          try {
            const bool mesh = ucol->geometry->type == urdf::Geometry::MESH;
            prim.shape = toShape(*ucol->geometry, source, link.name, mesh_index, lines);
            mesh_index += mesh ? 1 : 0;
          } catch (const std::invalid_argument& e) {
            throw InputError(source, lineOf(lines.get().link_line, link.name),
                             "link '" + link.name + "' collision", e.what());
          }
          prim.link_T_shape = toIsometry(ucol->origin);
          link.collisions.push_back(prim);
        }
        if (const auto& uin = ulink->inertial) {
          const std::array<double, 7> values{uin->mass, uin->ixx, uin->ixy, uin->ixz, uin->iyy, uin->iyz, uin->izz};
          if (!(uin->mass >= 0.0) || !std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); })) {
            throw InputError(source, lineOf(lines.get().link_line, link.name), "link '" + link.name + "' inertial",
                             "expected a finite mass >= 0 and a finite inertia");
          }
          link.inertial.mass = uin->mass;
          link.inertial.link_T_com = toIsometry(uin->origin);
          link.inertial.inertia << uin->ixx, uin->ixy, uin->ixz, uin->ixy, uin->iyy, uin->iyz, uin->ixz,
              uin->iyz, uin->izz;
        }
        const int self = static_cast<int>(model.links_.size());
        model.links_.push_back(std::move(link));
        return self;
      };
  // (link, parent index); children pushed in reverse name order so they pop in name order.
  std::vector<std::pair<urdf::LinkConstSharedPtr, int>> pending{{urdf_model->getRoot(), -1}};
  while (!pending.empty()) {
    const auto [ulink, parent] = pending.back();
    pending.pop_back();
    const int self = visit(ulink, parent);
    std::vector<urdf::LinkConstSharedPtr> children(ulink->child_links.begin(), ulink->child_links.end());
    std::sort(children.begin(), children.end(), [](const auto& a, const auto& b) { return a->name > b->name; });
    for (const auto& child : children) pending.emplace_back(child, self);
  }
  return model;
}

int RobotModel::linkIndex(const std::string& name) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return -1;
}

int RobotModel::jointIndex(const std::string& name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return -1;
}

Eigen::Isometry3d RobotModel::parentTLink(int link_index, double q) const {
  const Link& link = links_[static_cast<std::size_t>(link_index)];
  switch (link.joint_type) {
    case JointType::Fixed:
      return link.parent_T_joint;
    case JointType::Prismatic: {
      Eigen::Isometry3d t = link.parent_T_joint;
      t.translation() += link.parent_T_joint.linear() * (link.axis * q);
      return t;
    }
    case JointType::Revolute:
    case JointType::Continuous:
      break;
  }
  Eigen::Isometry3d t = link.parent_T_joint;
  const double c = std::cos(q), s = std::sin(q);
  if (link.axis.z() == 1.0) {
    // The common case (every Baxter joint): R_joint * Rz(q) only mixes the first two
    // columns of R_joint.
    const Eigen::Vector3d x = link.parent_T_joint.linear().col(0);
    const Eigen::Vector3d y = link.parent_T_joint.linear().col(1);
    t.linear().col(0) = c * x + s * y;
    t.linear().col(1) = c * y - s * x;
  } else {
    t.linear() = link.parent_T_joint.linear() * Eigen::AngleAxisd(q, link.axis).toRotationMatrix();
  }
  return t;
}

void RobotModel::computeLinkPoses(const Eigen::Ref<const Eigen::VectorXd>& joint_values,
                                  std::vector<Eigen::Isometry3d>& root_T_link) const {
  root_T_link.resize(links_.size());
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const Link& link = links_[i];
    if (link.parent < 0) {
      root_T_link[i].setIdentity();
      continue;
    }
    const double q = link.joint >= 0 ? joint_values[link.joint] : 0.0;
    root_T_link[i] = root_T_link[static_cast<std::size_t>(link.parent)] * parentTLink(static_cast<int>(i), q);
  }
}

}  // namespace safeplan
