#pragma once
// A scripted person: keyframed postures played over time. Planning uses t = 0; the
// simulation plays the rest.
#include <vector>

#include "safeplan/humans/human_parameters.hpp"

namespace safeplan::humans {

struct Keyframe {
  double time = 0.0;     ///< [s]
  HumanPosture posture;  ///< feet, heading, arms, head yaw and pitch at that time
};

class Timeline {
 public:
  /// `person` gives what does not change (name, frame, floor, height); its posture is
  /// ignored. Throws std::invalid_argument when there is no keyframe, a time is not finite,
  /// the times are not strictly increasing, or a keyframe's posture is invalid for `person`.
  Timeline(HumanParameters person, std::vector<Keyframe> keyframes);

  /// The person at time t [s]: piecewise-linear between the keyframes around t, the first
  /// keyframe before it and the last after it. The heading turns along the shorter arc (an
  /// exact half turn goes counter-clockwise) and comes back in (-pi, pi]; the head yaw, within
  /// a quarter turn either way, is interpolated straight, which is its shorter arc.
  /// Throws std::invalid_argument for a non-finite t.
  HumanParameters at(double t) const;

  double startTime() const { return keyframes_.front().time; }
  double endTime() const { return keyframes_.back().time; }
  const std::vector<Keyframe>& keyframes() const { return keyframes_; }

 private:
  HumanParameters person_;
  std::vector<Keyframe> keyframes_;
};

}  // namespace safeplan::humans
