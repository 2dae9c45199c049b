#pragma once
// Scratch workspaces for const, thread-safe interfaces (OMPL's validity checker, motion
// validator and objective are called from any thread through const methods): a call leases
// a workspace and gives it back when the lease ends. The pool grows to the number of
// concurrent callers and then allocates nothing more.
#include <functional>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace safeplan {

template <class Workspace>
class WorkspacePool {
 public:
  explicit WorkspacePool(std::function<std::unique_ptr<Workspace>()> make) : make_(std::move(make)) {}

  class Lease {
   public:
    Lease(WorkspacePool& pool, std::unique_ptr<Workspace> ws) : pool_(&pool), ws_(std::move(ws)) {}
    Lease(Lease&&) noexcept = default;
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Lease& operator=(Lease&&) = delete;
    ~Lease() {
      if (ws_) pool_->giveBack(std::move(ws_));
    }
    Workspace& operator*() const { return *ws_; }
    Workspace* operator->() const { return ws_.get(); }

   private:
    WorkspacePool* pool_;
    std::unique_ptr<Workspace> ws_;
  };

  Lease lease() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        std::unique_ptr<Workspace> ws = std::move(free_.back());
        free_.pop_back();
        return Lease(*this, std::move(ws));
      }
    }
    return Lease(*this, make_());
  }

 private:
  void giveBack(std::unique_ptr<Workspace> ws) {
    const std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(ws));
  }
  std::function<std::unique_ptr<Workspace>()> make_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Workspace>> free_;
};

}  // namespace safeplan
