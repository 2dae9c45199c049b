#pragma once
// Scratch workspaces for const, thread-safe interfaces (OMPL's validity checker, motion
// validator and objective are called from any thread through const methods): a call leases
// a workspace and gives it back when the lease ends. The pool grows to the number of
// concurrent callers and then allocates nothing more.
//
// No lock on the hot path (issue 15: a planner leases once per state and per motion): each
// thread keeps, in a few thread-local slots, a workspace of its own from each pool it uses
// (pools are told apart by an id that is never reused, and a slot whose pool is gone is free
// again). Only a thread's first lease from a pool, a lease nested inside another of the same
// pool on the same thread, or a thread using more pools at once than it has slots, takes the
// pool's mutex.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace safeplan {

template <class Workspace>
class WorkspacePool {
  struct Slot {
    std::uint64_t pool = 0;          ///< 0: empty
    Workspace* ws = nullptr;         ///< owned by the pool
    std::weak_ptr<const int> alive;  ///< expired once the pool is gone: the slot is free again
    bool busy = false;
  };
  static constexpr int kSlots = 8;
  static Slot* slots() {
    thread_local Slot s[kSlots];
    return s;
  }

 public:
  explicit WorkspacePool(std::function<std::unique_ptr<Workspace>()> make) : make_(std::move(make)) {}
  WorkspacePool(const WorkspacePool&) = delete;
  WorkspacePool& operator=(const WorkspacePool&) = delete;

  /// How many leases so far took the mutex (a thread's first, a nested one, or one beyond the
  /// thread's slots): what the hot path is meant to avoid.
  std::uint64_t lockedLeases() const { return locked_.load(std::memory_order_relaxed); }

  class Lease {
   public:
    Lease(WorkspacePool& pool, std::unique_ptr<Workspace> ws) : pool_(&pool), ws_(std::move(ws)), raw_(ws_.get()) {}
    explicit Lease(Slot& slot) : slot_(&slot), raw_(slot.ws) {}
    Lease(Lease&& other) noexcept
        : pool_(other.pool_), ws_(std::move(other.ws_)), slot_(std::exchange(other.slot_, nullptr)), raw_(other.raw_) {}
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Lease& operator=(Lease&&) = delete;
    ~Lease() {
      if (slot_) slot_->busy = false;
      if (ws_) pool_->giveBack(std::move(ws_));
    }
    Workspace& operator*() const { return *raw_; }
    Workspace* operator->() const { return raw_; }

   private:
    WorkspacePool* pool_ = nullptr;
    std::unique_ptr<Workspace> ws_;  // a lease from the shared free list
    Slot* slot_ = nullptr;           // a lease of this thread's own workspace
    Workspace* raw_ = nullptr;
  };

  Lease lease() {
    Slot* s = slots();
    Slot* empty = nullptr;
    for (int i = 0; i < kSlots; ++i) {
      if (s[i].pool == id_) {
        if (s[i].busy) return sharedLease();  // nested on this thread: another workspace
        s[i].busy = true;
        return Lease(s[i]);
      }
      if (empty == nullptr && (s[i].pool == 0 || s[i].alive.expired())) empty = &s[i];
    }
    // Every slot held by a pool that is still there: no caching (and no workspace lost).
    if (empty == nullptr) return sharedLease();
    // This thread's first lease from this pool: a workspace it keeps (the pool owns it), in a
    // slot that was empty or whose pool is gone.
    Workspace* ws = nullptr;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      locked_.fetch_add(1, std::memory_order_relaxed);
      owned_.push_back(make_());
      ws = owned_.back().get();
    }
    *empty = Slot{id_, ws, alive_, true};
    return Lease(*empty);
  }

 private:
  Lease sharedLease() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      locked_.fetch_add(1, std::memory_order_relaxed);
      if (!free_.empty()) {
        std::unique_ptr<Workspace> ws = std::move(free_.back());
        free_.pop_back();
        return Lease(*this, std::move(ws));
      }
    }
    return Lease(*this, make_());
  }
  void giveBack(std::unique_ptr<Workspace> ws) {
    const std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(ws));
  }
  static std::uint64_t nextId() {
    static std::atomic<std::uint64_t> next{1};
    return next.fetch_add(1, std::memory_order_relaxed);
  }
  const std::uint64_t id_ = nextId();
  const std::shared_ptr<const int> alive_ = std::make_shared<const int>(0);
  std::function<std::unique_ptr<Workspace>()> make_;
  std::mutex mutex_;
  std::atomic<std::uint64_t> locked_{0};
  std::vector<std::unique_ptr<Workspace>> free_;
  std::vector<std::unique_ptr<Workspace>> owned_;  // the threads' own (slots point at them)
};

}  // namespace safeplan
