#include "safeplan/humans/human_parameters.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace safeplan::humans {
namespace {

// One message format for every field: "human 'alice': left_arm.elbow_flexion must be in
// [0, 2.618] rad, got 3". NaN fails every comparison, so it is caught by the same test.
[[noreturn]] void fail(const HumanParameters& p, const std::string& field, const std::string& what, double value) {
  std::ostringstream out;
  out << "human '" << p.name << "': " << field << " " << what << ", got " << value;
  throw std::invalid_argument(out.str());
}

void requireFinite(const HumanParameters& p, const std::string& field, double value) {
  if (!std::isfinite(value)) fail(p, field, "must be finite", value);
}

void requireRange(const HumanParameters& p, const std::string& field, double value, double lo, double hi,
                  const char* unit) {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream range;
    range << "must be in [" << lo << ", " << hi << "] " << unit;
    fail(p, field, range.str(), value);
  }
}

void checkArm(const HumanParameters& p, const std::string& side, const ArmPosture& arm) {
  requireRange(p, side + ".shoulder_flexion", arm.shoulder_flexion, limits::kMinShoulderFlexion,
               limits::kMaxShoulderFlexion, "rad");
  requireRange(p, side + ".shoulder_abduction", arm.shoulder_abduction, limits::kMinShoulderAbduction,
               limits::kMaxShoulderAbduction, "rad");
  requireRange(p, side + ".elbow_flexion", arm.elbow_flexion, limits::kMinElbowFlexion, limits::kMaxElbowFlexion,
               "rad");
}

}  // namespace

void validate(const HumanParameters& p) {
  if (p.name.empty()) throw std::invalid_argument("human: the name must not be empty");
  if (p.name.find('/') != std::string::npos) {
    throw std::invalid_argument("human '" + p.name +
                                "': the name must not contain '/' (parts are named <name>/<part>)");
  }
  if (p.frame.empty()) throw std::invalid_argument("human '" + p.name + "': the frame must not be empty");
  requireFinite(p, "floor_z", p.floor_z);
  requireRange(p, "height", p.height, limits::kMinHeight, limits::kMaxHeight, "m");
  requireFinite(p, "feet.x", p.posture.feet.x());
  requireFinite(p, "feet.y", p.posture.feet.y());
  requireFinite(p, "heading", p.posture.heading);
  checkArm(p, "left_arm", p.posture.left_arm);
  checkArm(p, "right_arm", p.posture.right_arm);
  requireRange(p, "head_yaw", p.posture.head_yaw, -limits::kMaxHeadYaw, limits::kMaxHeadYaw, "rad");
  requireRange(p, "head_pitch", p.posture.head_pitch, -limits::kMaxHeadPitch, limits::kMaxHeadPitch, "rad");
}

}  // namespace safeplan::humans
