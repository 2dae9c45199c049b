// libFuzzer target: the batch-file reader (loadBatchFile) on arbitrary bytes. It reads a
// path, so each input is written to one file and read back. The file stands in a temporary
// copy of scenarios/ made of symbolic links (batches/ a real folder), so that the seed
// batches' relative scenario paths ("../detour.yaml") and those scenarios' robots resolve.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include <unistd.h>

#include "fuzz_support.hpp"
#include "safeplan/batch/batch_file.hpp"

namespace {

namespace fs = std::filesystem;

// The fuzzer's scratch tree, removed when the process ends (libFuzzer ends by exit()).
struct ScratchTree {
  fs::path root;
  ~ScratchTree() {
    std::error_code ec;
    fs::remove_all(root, ec);  // the links only, never what they point to
  }
};

std::string makeBatchPath() {
  const fs::path scenarios = fs::path(SAFEPLAN_SOURCE_DIR) / "scenarios";
  static const ScratchTree tree{fs::temp_directory_path() / ("safeplan-fuzz-batch-" + std::to_string(::getpid()))};
  const fs::path& root = tree.root;
  fs::create_directories(root / "batches");
  for (const auto& entry : fs::directory_iterator(scenarios)) {
    if (entry.path().filename() == "batches") continue;
    std::error_code ec;
    fs::create_symlink(entry.path(), root / entry.path().filename(), ec);
  }
  return (root / "batches" / "fuzz.yaml").string();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = makeBatchPath();
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return safeplan::fuzz::expectOnlyInputErrors([&] { safeplan::batch::loadBatchFile(path); });
}
