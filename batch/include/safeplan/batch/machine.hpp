#pragma once
// The machine and the build a batch ran on, for results.db and the report.
#include <string>

namespace safeplan::batch {

struct Machine {
  std::string host;      ///< the host name
  std::string cpu;       ///< /proc/cpuinfo's model name and the number of processors
  std::string version;   ///< safeplan's version
  std::string revision;  ///< the git revision it was built from ("unknown" outside a checkout)
};

Machine thisMachine();

}  // namespace safeplan::batch
