#include "safeplan/sim/frame_recorder.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "safeplan/base/child_process.hpp"
#include "safeplan/base/error.hpp"

namespace safeplan::sim {
namespace {

namespace fs = std::filesystem;

std::string frameName(std::size_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05zu.png", k);
  return name;
}

}  // namespace

SceneView frameView(const Simulation& sim, EndEffectorPaths paths, bool colour_by_clearance) {
  SceneView view = viewOf(sim.world());
  view.paths = std::move(paths);
  if (colour_by_clearance && !sim.steps().empty()) view.weighted_clearance = sim.steps().back().measurement.weighted.distance;
  return view;
}

std::pair<int, int> parseImageSize(const std::string& text, const std::string& field) {
  const std::size_t x = text.find('x');
  int w = 0, h = 0;
  std::size_t used_w = 0, used_h = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    w = std::stoi(text.substr(0, x), &used_w);
    h = std::stoi(text.substr(x + 1), &used_h);
  } catch (const std::exception&) {
    throw InputError("command line", 0, field, "expected WIDTHxHEIGHT in pixels (e.g. 640x480), found '" + text + "'");
  }
  if (used_w != x || used_h != text.size() - x - 1 || w < 1 || h < 1 || w > 8192 || h > 8192) {
    throw InputError("command line", 0, field, "expected WIDTHxHEIGHT, each 1 to 8192 pixels, found '" + text + "'");
  }
  return {w, h};
}

namespace {

FrameOptions checkedFrameOptions(const FrameOptions& options) {
  if (!(options.fps > 0.0 && std::isfinite(options.fps))) throw SettingError("fps", "expected a positive frame rate [1/s]");
  return options;
}

}  // namespace

// The options are checked before any folder is made (member order: options_ first).
FrameRecorder::FrameRecorder(std::string folder, FrameOptions options, EndEffectorPaths paths)
    : options_(checkedFrameOptions(options)),
      paths_(std::move(paths)),
      output_(std::move(folder), "--frames"),
      renderer_(options.width, options.height) {}

void FrameRecorder::capture(const Simulation& sim) {
  // Frame k is due at k / fps; half a control step of slack takes the nearest state.
  const double slack = 0.5 / sim.options().control_rate;
  while (static_cast<double>(frames_) / options_.fps <= sim.time() + slack) {
    writePng((fs::path(output_.path()) / frameName(frames_)).string(),
             renderer_.render(frameView(sim, paths_, options_.colour_by_clearance)), "--frames");
    ++frames_;
  }
}

bool FrameRecorder::encodeVideo() const {
  if (frames_ == 0 || !findProgram("ffmpeg")) return false;
  const fs::path folder = output_.path();
  const std::string log = (folder / ".ffmpeg.log").string();
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", options_.fps);
  // yuv420p for players everywhere; H.264 wants even sizes, so odd ones are padded by a pixel.
  // ffmpeg's messages go to the log: the error below quotes its last line (issue 13, item 17).
  const ProgramResult r = runProgram({"ffmpeg", "-nostdin", "-y", "-loglevel", "error", "-framerate", rate, "-i",
                                      (folder / "frame_%05d.png").string(), "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                      "-c:v", "libx264", "-pix_fmt", "yuv420p", "-f", "mp4", (folder / "video.mp4").string()},
                                     log);
  std::error_code ignored;
  fs::remove(log, ignored);
  if (r.status != 0) {
    throw InputError((fs::path(output_.folder()) / "video.mp4").string(), 0, "--frames",
                     "ffmpeg failed to encode the frames (status " + std::to_string(r.status) + ")" +
                         (r.last_line.empty() ? std::string() : ": " + r.last_line));
  }
  return true;
}

FrameRecording FrameRecorder::record(Simulation& sim) {
  capture(sim);
  while (!sim.finished()) {
    sim.advance();
    capture(sim);
  }
  const bool video = encodeVideo();
  std::optional<std::string> video_path;
  if (video) video_path = (fs::path(output_.folder()) / "video.mp4").string();
  return {output_.folder(), frames_, options_, video_path};
}

}  // namespace safeplan::sim
