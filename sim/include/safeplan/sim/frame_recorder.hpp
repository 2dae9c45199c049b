#pragma once
// Frames of a simulation run (issue 5): PNG images at a chosen rate and size, and an MP4 made
// of them when ffmpeg is on the PATH.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "safeplan/sim/renderer.hpp"
#include "safeplan/sim/simulation.hpp"

namespace safeplan::sim {

/// "WxH" (e.g. "640x480") -> (W, H), each 1..8192. Throws InputError naming `field`.
std::pair<int, int> parseImageSize(const std::string& text, const std::string& field);

struct FrameOptions {
  double fps = 25.0;
  int width = 640, height = 480;
  bool colour_by_clearance = false;  ///< robot coloured by its weighted clearance at the frame
};

/// What a recorded run left behind (SIM.json's settings.frames, sim_report.hpp).
struct FrameRecording {
  std::string folder;
  std::size_t count = 0;  ///< frame_00000.png ... frame_{count-1}.png
  FrameOptions options;
  std::optional<std::string> video;  ///< folder/video.mp4, when ffmpeg made one
};

/// The scene of `sim` as it is now, with the planned end-effector `paths` drawn (one per tip,
/// plannedPaths()) and, when `colour_by_clearance`, the robot coloured by the latest weighted
/// clearance: what a frame shows.
SceneView frameView(const Simulation& sim, EndEffectorPaths paths, bool colour_by_clearance);

class FrameRecorder {
 public:
  /// Creates `folder` if needed (InputError naming it when it cannot). `paths` are the
  /// planned end-effector paths drawn as lines (root frame, one per tip: plannedPaths()).
  FrameRecorder(std::string folder, FrameOptions options, EndEffectorPaths paths);

  /// Writes every frame due by the simulation's current time (frame k at k / fps), from the
  /// world as it is now. Call after each control step (and once before the first).
  void capture(const Simulation& sim);
  std::size_t frames() const { return frames_; }
  /// Encodes folder/video.mp4 (H.264) from the frames when ffmpeg is on the PATH; the path of
  /// the video, or nullopt without ffmpeg or frames. Throws InputError when ffmpeg fails.
  std::optional<std::string> encodeVideo() const;

  /// The whole recording: runs `sim` to its end, capturing before the first step and after
  /// every one, then encodes the video.
  FrameRecording record(Simulation& sim);

 private:
  std::string folder_;
  FrameOptions options_;
  EndEffectorPaths paths_;
  Renderer renderer_;
  std::size_t frames_ = 0;
};

}  // namespace safeplan::sim
