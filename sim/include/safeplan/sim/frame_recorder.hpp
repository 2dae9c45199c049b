#pragma once
// Frames of a simulation run (issue 5): PNG images at a chosen rate and size, and an MP4 made
// of them when ffmpeg is on the PATH. They reach their folder together at the end of the
// recording or not at all (a FolderOutput: issue 13, item 14).
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "safeplan/base/folder_output.hpp"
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

/// The scene of `sim` as it is now, with the end-effector `paths` drawn (one per tip,
/// executedPaths()) and, when `colour_by_clearance`, the robot coloured by the latest weighted
/// clearance: what a frame shows.
SceneView frameView(const Simulation& sim, EndEffectorPaths paths, bool colour_by_clearance);

class FrameRecorder {
 public:
  /// Creates `folder` if needed, and the temporary folder the frames go to until record()
  /// ends (InputError naming it when either cannot be made). `paths` are the
  /// end-effector paths drawn as lines (root frame, one per tip: executedPaths()).
  FrameRecorder(std::string folder, FrameOptions options, EndEffectorPaths paths);

  /// The whole recording: runs `sim` to its end, writing every frame due (frame k at k / fps)
  /// before the first step and after every one, and encodes video.mp4 (H.264) from them when
  /// ffmpeg is on the PATH, all in the temporary folder. Throws InputError when a frame cannot
  /// be written or ffmpeg fails (with ffmpeg's last line). The recording names the files
  /// where commit() puts them.
  FrameRecording record(Simulation& sim);
  /// Moves the frames and the video into the folder (FolderOutput::commit()). Without it,
  /// nothing reaches the folder: a caller with more to write (SIM.json) commits last.
  void commit() { output_.commit(); }

 private:
  void capture(const Simulation& sim);
  bool encodeVideo() const;

  FrameOptions options_;
  EndEffectorPaths paths_;
  FolderOutput output_;
  Renderer renderer_;
  std::size_t frames_ = 0;
};

}  // namespace safeplan::sim
