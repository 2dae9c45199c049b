#include "safeplan/base/interrupt_cleanup.hpp"

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <pthread.h>
#include <unistd.h>

namespace safeplan {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, bool> temporaries;  // path -> is a folder
  std::set<pid_t> children;
};

Registry& registry() {
  static Registry* r = new Registry;  // never destroyed: the clean-up thread may outlive main()'s statics
  return *r;
}

[[noreturn]] void cleanUpAndExit(int sig) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);  // held to the end: no commit or spawn slips in
  for (const pid_t child : r.children) ::kill(child, SIGKILL);
  std::size_t removed = 0;
  for (const auto& [path, folder] : r.temporaries) {
    std::error_code ec;
    if (folder ? std::filesystem::remove_all(path, ec) > 0 : std::filesystem::remove(path, ec)) ++removed;
  }
  std::fprintf(stderr, "interrupted by %s: stopped; %zu unfinished output%s removed\n",
               sig == SIGINT ? "SIGINT" : "SIGTERM", removed, removed == 1 ? "" : "s");
  std::fflush(stderr);
  ::_exit(128 + sig);
}

}  // namespace

void installInterruptCleanup() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  registry();  // made before the thread can need it
  std::thread([set] {
    int sig = 0;
    while (sigwait(&set, &sig) != 0) {
    }
    cleanUpAndExit(sig);
  }).detach();
}

namespace internal {

void registerTemporary(const std::string& path, bool folder) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.temporaries[path] = folder;
}
void unregisterTemporary(const std::string& path) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.temporaries.erase(path);
}
void registerChild(pid_t pid) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.children.insert(pid);
}
void unregisterChild(pid_t pid) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.children.erase(pid);
}

}  // namespace internal
}  // namespace safeplan
