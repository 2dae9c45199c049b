// WorkspacePool (issue 15: no lock on the hot path): a thread keeps its own workspace per pool;
// nested leases, many threads, pools that come and go, and more pools than slots each still
// get a workspace no one else holds, and the pool stops allocating once every caller has one.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <set>
#include <thread>
#include <vector>

#include "safeplan/base/workspace_pool.hpp"

namespace {

using safeplan::WorkspacePool;

struct Scratch {
  std::atomic<int> users{0};  // leases holding it right now
  int value = 0;
};

struct CountingPool {
  std::atomic<int> made{0};
  WorkspacePool<Scratch> pool{[this] {
    ++made;
    return std::make_unique<Scratch>();
  }};
};

TEST(WorkspacePool, OneThreadReusesOneWorkspace) {
  CountingPool p;
  Scratch* first = nullptr;
  for (int i = 0; i < 1000; ++i) {
    auto lease = p.pool.lease();
    if (first == nullptr) first = &*lease;
    EXPECT_EQ(&*lease, first);
  }
  EXPECT_EQ(p.made.load(), 1);
  EXPECT_EQ(p.pool.lockedLeases(), 1u);  // the first lease only
}

TEST(WorkspacePool, NestedLeasesGetDifferentWorkspaces) {
  CountingPool p;
  auto outer = p.pool.lease();
  auto inner = p.pool.lease();
  EXPECT_NE(&*outer, &*inner);
  {
    auto third = p.pool.lease();
    EXPECT_NE(&*third, &*outer);
    EXPECT_NE(&*third, &*inner);
  }
  EXPECT_LE(p.made.load(), 3);
}

TEST(WorkspacePool, ConcurrentThreadsNeverShareAWorkspace) {
  CountingPool p;
  std::atomic<bool> shared{false};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 20000; ++i) {
        auto lease = p.pool.lease();
        if (lease->users.fetch_add(1) != 0) shared = true;
        lease->value += 1;  // a data race here if two threads held it (ThreadSanitizer)
        lease->users.fetch_sub(1);
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_FALSE(shared.load());
  EXPECT_LE(p.made.load(), 4);  // one per thread
}

TEST(WorkspacePool, PoolsThatComeAndGoKeepCaching) {
  // Far more pools than a thread has slots, one after another: each one's slot is free again
  // once it is gone, so each pool makes one workspace and locks once however many leases it
  // serves (with the slots left to pools that are gone, every lease would lock).
  for (int k = 0; k < 50; ++k) {
    CountingPool p;
    for (int i = 0; i < 10; ++i) {
      auto lease = p.pool.lease();
    }
    EXPECT_EQ(p.made.load(), 1) << "pool " << k;
    EXPECT_EQ(p.pool.lockedLeases(), 1u) << "pool " << k;
  }
}

TEST(WorkspacePool, MorePoolsAtOnceThanSlotsStillServeAndStopGrowing) {
  std::vector<std::unique_ptr<CountingPool>> pools;
  for (int k = 0; k < 12; ++k) pools.push_back(std::make_unique<CountingPool>());
  for (int round = 0; round < 100; ++round) {
    std::set<Scratch*> seen;
    for (auto& p : pools) {
      auto lease = p->pool.lease();
      EXPECT_TRUE(seen.insert(&*lease).second);  // every pool its own workspace
    }
  }
  for (auto& p : pools) EXPECT_LE(p->made.load(), 1);  // cached, or one on the shared list
}

}  // namespace
