#include "safeplan/batch/machine.hpp"

#include <fstream>
#include <thread>

#include <unistd.h>

#ifndef SAFEPLAN_VERSION
#error "SAFEPLAN_VERSION is set by batch/CMakeLists.txt"
#endif

namespace safeplan::batch {

namespace internal {
const char* revision();  // build/batch/revision.cpp, written by revision.cmake at every build
}

Machine thisMachine() {
  Machine m;
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) == 0) m.host = host;
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) m.cpu = line.substr(colon + 2);
      break;
    }
  }
  m.cpu += " (" + std::to_string(std::thread::hardware_concurrency()) + " processors)";
  m.version = SAFEPLAN_VERSION;
  m.revision = internal::revision();
  return m;
}

}  // namespace safeplan::batch
