#include "stale_temporaries.hpp"

#include <cerrno>
#include <system_error>

#include <signal.h>
#include <unistd.h>

namespace safeplan::internal {

void removeStaleTemporaries(const std::filesystem::path& folder, const std::string& prefix) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (fs::directory_iterator it(folder.empty() ? fs::path(".") : folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.size() > 10 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long long number = std::stoll(digits);
    if (number <= 0 || number > 2147483647) continue;
    const auto pid = static_cast<pid_t>(number);
    if (pid == ::getpid() || !(::kill(pid, 0) == -1 && errno == ESRCH)) continue;
    std::error_code ignored;
    const fs::file_status status = fs::symlink_status(it->path(), ignored);
    if (fs::is_regular_file(status)) fs::remove(it->path(), ignored);
    if (fs::is_directory(status)) fs::remove_all(it->path(), ignored);
  }
}

}  // namespace safeplan::internal
