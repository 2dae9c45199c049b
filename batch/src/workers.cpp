#include "safeplan/batch/workers.hpp"
#include "safeplan/base/error.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <deque>
#include <exception>
#include <optional>

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace safeplan::batch {
namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop = 0;
void onStopSignal(int) { g_stop = 1; }

// Messages from a worker: a type byte ('R' a result, 'F' a failure the worker caught), an
// 8-byte length, then the text.
bool writeAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool readAll(int fd, char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::read(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

void sendMessage(int fd, char type, const std::string& text) {
  const std::uint64_t size = text.size();
  char header[9];
  header[0] = type;
  std::memcpy(header + 1, &size, 8);
  if (!writeAll(fd, header, 9) || !writeAll(fd, text.data(), text.size())) ::_exit(3);
}

[[noreturn]] void workerLoop(pid_t parent, int commands, int results, const std::function<std::string(std::size_t)>& work) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(0);  // the parent died before the line above
  // Only the standard streams and this worker's two pipe ends stay open: a descriptor
  // inherited from the parent (the results folder's lock, the database) would otherwise be
  // held by a worker until it has died too, and a batch restarted at once would find the
  // folder locked.
  const int c = ::fcntl(commands, F_DUPFD, 100), r = ::fcntl(results, F_DUPFD, 101);
  if (c < 0 || r < 0 || ::dup2(c, 3) != 3 || ::dup2(r, 4) != 4) ::_exit(4);
  ::closefrom(5);
  commands = 3;
  results = 4;
  std::signal(SIGINT, SIG_IGN);
  std::signal(SIGTERM, SIG_IGN);
  std::signal(SIGPIPE, SIG_DFL);
  for (;;) {
    std::uint64_t run = 0;
    if (!readAll(commands, reinterpret_cast<char*>(&run), 8) || run == 0) ::_exit(0);
    try {
      sendMessage(results, 'R', work(static_cast<std::size_t>(run)));
    } catch (const std::exception& e) {
      sendMessage(results, 'F', std::string("exception: ") + e.what());
    } catch (...) {
      sendMessage(results, 'F', "exception of an unknown type");
    }
  }
}

std::string describeExit(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = ::strsignal(sig);
    return "the worker was killed by signal " + std::to_string(sig) + " (" + (name ? name : "?") + ")";
  }
  if (WIFEXITED(status)) return "the worker exited with status " + std::to_string(WEXITSTATUS(status));
  return "the worker ended";
}

struct Worker {
  pid_t pid = -1;
  int commands = -1;  // parent -> worker
  int results = -1;   // worker -> parent
  std::optional<std::size_t> run;
  Clock::time_point started;
  std::string buffer;
  pid_t last_pid = -1;  // for reports after the worker is gone
};

class Pool {
 public:
  Pool(const WorkerOptions& options, const std::function<std::string(std::size_t)>& work,
       const std::function<void(const RunReport&)>& done)
      : options_(options), work_(work), done_(done) {}

  ~Pool() {
    for (Worker& w : workers_) stop(w, SIGKILL);
  }

  bool run(const std::vector<std::size_t>& runs) {
    std::deque<std::size_t> pending(runs.begin(), runs.end());
    const std::size_t count = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, options_.workers)), runs.size());
    for (std::size_t i = 0; i < count; ++i) workers_.push_back(spawn());
    std::size_t in_flight = 0;
    while (!pending.empty() || in_flight > 0) {
      if (g_stop) return false;
      for (Worker& w : workers_) {
        if (w.run || pending.empty()) continue;
        if (w.pid < 0) w = spawn();
        const std::uint64_t r = pending.front();
        if (!writeAll(w.commands, reinterpret_cast<const char*>(&r), 8)) {
          lost(w, "cannot hand the run to the worker");
          continue;
        }
        pending.pop_front();
        w.run = static_cast<std::size_t>(r);
        w.started = Clock::now();
        ++in_flight;
      }
      std::vector<pollfd> fds;
      std::vector<Worker*> polled;
      int wait_ms = 1000;
      for (Worker& w : workers_) {
        if (!w.run) continue;
        fds.push_back({w.results, POLLIN, 0});
        polled.push_back(&w);
        const double left = options_.timeout - std::chrono::duration<double>(Clock::now() - w.started).count();
        // Clamped as a double: a timeout of days in milliseconds is beyond an int.
        wait_ms = static_cast<int>(std::clamp(left * 1000.0 + 1.0, 0.0, static_cast<double>(wait_ms)));
      }
      const int n = ::poll(fds.data(), fds.size(), wait_ms);
      if (g_stop) return false;
      if (n < 0 && errno != EINTR) throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
      for (std::size_t i = 0; i < fds.size() && n > 0; ++i) {
        if (fds[i].revents == 0) continue;
        Worker& w = *polled[i];
        char chunk[65536];
        const ssize_t got = ::read(w.results, chunk, sizeof chunk);
        if (got > 0) {
          w.buffer.append(chunk, static_cast<std::size_t>(got));
          if (takeMessage(w)) --in_flight;
        } else if (got == 0 || (errno != EINTR && errno != EAGAIN)) {
          lost(w, "");
          --in_flight;
        }
      }
      for (Worker& w : workers_) {
        if (w.run && std::chrono::duration<double>(Clock::now() - w.started).count() > options_.timeout) {
          stop(w, SIGKILL);
          report(w, false, "", "timed out after " + numberText(options_.timeout) + " s (the worker was killed)");
          --in_flight;
        }
      }
    }
    for (Worker& w : workers_) stop(w, 0);
    return true;
  }

 private:
  Worker spawn() {
    int to_child[2], from_child[2];
    if (::pipe(to_child) != 0 || ::pipe(from_child) != 0) throw std::runtime_error("cannot create a pipe for a worker");
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("cannot start a worker: ") + std::strerror(errno));
    if (pid == 0) {
      // Only this worker's own ends stay open: another worker's end held here would keep
      // its pipe from reporting the end of a worker that died.
      for (const Worker& other : workers_) {
        if (other.commands >= 0) ::close(other.commands);
        if (other.results >= 0) ::close(other.results);
      }
      ::close(to_child[1]);
      ::close(from_child[0]);
      workerLoop(parent, to_child[0], from_child[1], work_);
    }
    ::close(to_child[0]);
    ::close(from_child[1]);
    Worker w;
    w.pid = pid;
    w.last_pid = pid;
    w.commands = to_child[1];
    w.results = from_child[0];
    return w;
  }

  // A complete message in the buffer: report it and free the worker.
  bool takeMessage(Worker& w) {
    if (w.buffer.size() < 9) return false;
    std::uint64_t size = 0;
    std::memcpy(&size, w.buffer.data() + 1, 8);
    if (w.buffer.size() < 9 + size) return false;
    const char type = w.buffer[0];
    std::string text = w.buffer.substr(9, size);
    w.buffer.erase(0, 9 + size);
    if (type == 'R') {
      report(w, true, std::move(text), "");
    } else {
      report(w, false, "", text);
    }
    return true;
  }

  // Closes the worker's pipes and waits for it to end; its exit status.
  int reap(Worker& w) {
    ::close(w.commands);
    ::close(w.results);
    int status = 0;
    while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
    w.pid = -1;
    w.commands = w.results = -1;
    w.buffer.clear();
    return status;
  }

  // The worker's pipe ended: it died, with or without a run in flight.
  void lost(Worker& w, const std::string& why) {
    const int status = reap(w);
    if (w.run) report(w, false, "", why.empty() ? describeExit(status) : why + "; " + describeExit(status));
  }

  // Ends a worker: by a signal, or (sig 0) by telling it to quit after its run.
  void stop(Worker& w, int sig) {
    if (w.pid < 0) return;
    if (sig != 0) {
      ::kill(w.pid, sig);
    } else {
      const std::uint64_t quit = 0;
      writeAll(w.commands, reinterpret_cast<const char*>(&quit), 8);
    }
    reap(w);
  }

  void report(Worker& w, bool finished, std::string message, std::string failure) {
    RunReport r;
    r.run = *w.run;
    r.finished = finished;
    r.message = std::move(message);
    r.failure = std::move(failure);
    r.worker = static_cast<int>(w.last_pid);
    w.run.reset();
    done_(r);
  }

  WorkerOptions options_;
  const std::function<std::string(std::size_t)>& work_;
  const std::function<void(const RunReport&)>& done_;
  std::vector<Worker> workers_;
};

// The parent's SIGINT, SIGTERM and SIGPIPE dispositions while the workers run.
class SignalScope {
 public:
  SignalScope() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: poll() returns at once
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGPIPE, &ignore, &old_pipe_);
  }
  ~SignalScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    sigaction(SIGPIPE, &old_pipe_, nullptr);
  }

 private:
  struct sigaction old_int_ {}, old_term_ {}, old_pipe_ {};
};

}  // namespace

bool runInWorkers(const std::vector<std::size_t>& runs, const WorkerOptions& options,
                  const std::function<std::string(std::size_t)>& work,
                  const std::function<void(const RunReport&)>& done) {
  SignalScope signals;
  Pool pool(options, work, done);
  return pool.run(runs);
}

}  // namespace safeplan::batch
