#include "safeplan/sim/frame_recorder.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "safeplan/base/atomic_file.hpp"
#include "safeplan/base/error.hpp"

extern char** environ;

namespace safeplan::sim {
namespace {

namespace fs = std::filesystem;

// Runs a program found on the PATH with its arguments (no shell, so any file name is safe);
// its exit status, or -1 when it cannot be started.
int runProgram(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool onPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string dirs = path;
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path candidate = fs::path(dirs.substr(start, end - start)) / program;
    if (::access(candidate.c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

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

FrameRecorder::FrameRecorder(std::string folder, FrameOptions options, EndEffectorPaths paths)
    : folder_(std::move(folder)), options_(options), paths_(std::move(paths)), renderer_(options.width, options.height) {
  if (!(options_.fps > 0.0)) throw SettingError("fps", "expected a positive frame rate [1/s]");  // before any folder is made
  std::error_code ec;
  fs::create_directories(folder_, ec);
  if (ec || !fs::is_directory(folder_)) throw InputError(folder_, 0, "--frames", "cannot create the frames folder");
}

void FrameRecorder::capture(const Simulation& sim) {
  // Frame k is due at k / fps; half a control step of slack takes the nearest state.
  const double slack = 0.5 / sim.options().control_rate;
  while (static_cast<double>(frames_) / options_.fps <= sim.time() + slack) {
    writePng((fs::path(folder_) / frameName(frames_)).string(),
             renderer_.render(frameView(sim, paths_, options_.colour_by_clearance)), "--frames");
    ++frames_;
  }
}

std::optional<std::string> FrameRecorder::encodeVideo() const {
  if (frames_ == 0 || !onPath("ffmpeg")) return std::nullopt;
  const fs::path video = fs::path(folder_) / "video.mp4";
  AtomicFile file(video.string(), "--frames");
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", options_.fps);
  // yuv420p for players everywhere; H.264 wants even sizes, so odd ones are padded by a pixel.
  const int status = runProgram({"ffmpeg", "-y", "-loglevel", "error", "-framerate", rate, "-i",
                                 (fs::path(folder_) / "frame_%05d.png").string(), "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                 "-c:v", "libx264", "-pix_fmt", "yuv420p", "-f", "mp4", file.path()});
  if (status != 0) {
    throw InputError(video.string(), 0, "--frames", "ffmpeg failed to encode the frames (status " + std::to_string(status) + ")");
  }
  file.commit();
  return video.string();
}

FrameRecording FrameRecorder::record(Simulation& sim) {
  capture(sim);
  while (!sim.finished()) {
    sim.advance();
    capture(sim);
  }
  return {folder_, frames_, options_, encodeVideo()};
}

}  // namespace safeplan::sim
