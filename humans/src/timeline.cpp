#include "safeplan/humans/timeline.hpp"
#include "safeplan/base/error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace safeplan::humans {
namespace {

double lerp(double a, double b, double s) { return a + s * (b - a); }

// Wraps to (-pi, pi].
double wrapAngle(double angle) {
  double w = std::remainder(angle, 2.0 * std::numbers::pi);  // [-pi, pi]
  if (w <= -std::numbers::pi) w += 2.0 * std::numbers::pi;
  return w;
}

// Along the shorter arc: a person turning from 170 deg to -170 deg turns 20 deg, not 340.
double lerpAngle(double a, double b, double s) { return a + s * wrapAngle(b - a); }

ArmPosture lerp(const ArmPosture& a, const ArmPosture& b, double s) {
  return {lerp(a.shoulder_flexion, b.shoulder_flexion, s), lerp(a.shoulder_abduction, b.shoulder_abduction, s),
          lerp(a.elbow_flexion, b.elbow_flexion, s)};
}

HumanPosture lerp(const HumanPosture& a, const HumanPosture& b, double s) {
  HumanPosture out;
  out.feet = a.feet + s * (b.feet - a.feet);
  out.heading = lerpAngle(a.heading, b.heading, s);
  out.left_arm = lerp(a.left_arm, b.left_arm, s);
  out.right_arm = lerp(a.right_arm, b.right_arm, s);
  // Head yaws lie within a quarter turn either way, so |b - a| <= pi and the straight way IS
  // the shorter arc. At an exact half turn (pi/2 to -pi/2) lerpAngle would go round the back
  // of the head, out of the yaw range; the straight way stays inside it.
  out.head_yaw = lerp(a.head_yaw, b.head_yaw, s);
  out.head_pitch = lerp(a.head_pitch, b.head_pitch, s);
  return out;
}

}  // namespace

Timeline::Timeline(HumanParameters person, std::vector<Keyframe> keyframes)
    : person_(std::move(person)), keyframes_(std::move(keyframes)) {
  const std::string who = "timeline of human '" + person_.name + "': ";
  if (keyframes_.empty()) throw std::invalid_argument(who + "needs at least one keyframe");
  for (std::size_t i = 0; i < keyframes_.size(); ++i) {
    const Keyframe& k = keyframes_[i];
    if (!std::isfinite(k.time)) {
      throw std::invalid_argument(who + "keyframe " + std::to_string(i) + ": the time must be finite");
    }
    if (i > 0 && !(k.time > keyframes_[i - 1].time)) {
      throw std::invalid_argument(who + "keyframe " + std::to_string(i) + ": times must be strictly increasing, got " +
                                  numberText(k.time) + " s after " + numberText(keyframes_[i - 1].time) + " s");
    }
    // Every keyframe is checked now, so at() cannot produce an invalid person later: all the
    // ranges are intervals, and linear interpolation stays inside them.
    HumanParameters p = person_;
    p.posture = k.posture;
    try {
      validate(p);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(who + "keyframe " + std::to_string(i) + ": " + e.what());
    }
  }
}

HumanParameters Timeline::at(double t) const {
  if (!std::isfinite(t)) {
    throw std::invalid_argument("timeline of human '" + person_.name + "': the time must be finite");
  }
  HumanParameters p = person_;
  if (t <= keyframes_.front().time) {
    p.posture = keyframes_.front().posture;
  } else if (t >= keyframes_.back().time) {
    p.posture = keyframes_.back().posture;
  } else {
    // First keyframe strictly after t; t > front, so it is not the first.
    const auto next = std::upper_bound(keyframes_.begin(), keyframes_.end(), t,
                                       [](double time, const Keyframe& k) { return time < k.time; });
    const auto prev = next - 1;
    const double s = (t - prev->time) / (next->time - prev->time);
    p.posture = lerp(prev->posture, next->posture, s);
  }
  p.posture.heading = wrapAngle(p.posture.heading);
  return p;
}

}  // namespace safeplan::humans
