// engine::LatestWorker: the newest request wins, a superseded job is cancelled and publishes
// nothing, WaitFor returns once the request (or a newer one) is done, the destructor joins.

#include "engine/worker.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace apprentice::engine {
namespace {

using namespace std::chrono_literals;

TEST(LatestWorker, PublishesTheResultOfARequestWithItsId) {
  LatestWorker<int> worker;
  EXPECT_EQ(worker.Latest(), nullptr);
  EXPECT_EQ(worker.LatestId(), 0u);
  const uint64_t id = worker.Request([](uint64_t request, std::stop_token) { return std::make_shared<const int>(static_cast<int>(request) * 10); });
  ASSERT_TRUE(worker.WaitFor(id, 10s));
  ASSERT_NE(worker.Latest(), nullptr);
  EXPECT_EQ(*worker.Latest(), static_cast<int>(id) * 10);
  EXPECT_EQ(worker.LatestId(), id);
  EXPECT_FALSE(worker.Busy());
}

TEST(LatestWorker, ANewerRequestCancelsTheRunningOneWhichPublishesNothing) {
  LatestWorker<int> worker;
  std::atomic<bool> started{false}, saw_stop{false};
  const uint64_t slow = worker.Request([&](uint64_t, std::stop_token stop) -> std::shared_ptr<const int> {
    started = true;
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (!stop.stop_requested() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(1ms);
    saw_stop = stop.stop_requested();
    return std::make_shared<const int>(-1);  // returned after the stop: must not be published
  });
  while (!started) std::this_thread::sleep_for(1ms);
  EXPECT_TRUE(worker.Busy());
  const uint64_t fast = worker.Request([](uint64_t, std::stop_token) { return std::make_shared<const int>(7); });
  EXPECT_GT(fast, slow);
  ASSERT_TRUE(worker.WaitFor(slow, 10s)) << "waiting on a superseded request returns once the newer one is in";
  ASSERT_TRUE(worker.WaitFor(fast, 10s));
  EXPECT_TRUE(saw_stop);
  EXPECT_EQ(*worker.Latest(), 7);
  EXPECT_EQ(worker.LatestId(), fast);
}

TEST(LatestWorker, OnlyTheNewestOfSeveralWaitingRequestsRuns) {
  LatestWorker<int> worker;
  std::atomic<int> runs{0};
  std::atomic<bool> started{false}, release{false};
  worker.Request([&](uint64_t, std::stop_token) -> std::shared_ptr<const int> {
    started = true;
    while (!release) std::this_thread::sleep_for(1ms);  // ignores its stop: the others queue behind it
    ++runs;
    return nullptr;
  });
  while (!started) std::this_thread::sleep_for(1ms);
  uint64_t last = 0;
  for (int k = 0; k < 5; ++k)
    last = worker.Request([&, k](uint64_t, std::stop_token) { ++runs; return std::make_shared<const int>(k); });
  release = true;
  ASSERT_TRUE(worker.WaitFor(last, 10s));
  EXPECT_EQ(runs.load(), 2) << "the blocking job and the newest waiting one; the other four were superseded";
  EXPECT_EQ(*worker.Latest(), 4);
}

TEST(LatestWorker, TheDestructorCancelsAndJoins) {
  std::atomic<bool> saw_stop{false};
  {
    LatestWorker<int> worker;
    std::atomic<bool> started{false};
    worker.Request([&](uint64_t, std::stop_token stop) -> std::shared_ptr<const int> {
      started = true;
      while (!stop.stop_requested()) std::this_thread::sleep_for(1ms);
      saw_stop = true;
      return nullptr;
    });
    while (!started) std::this_thread::sleep_for(1ms);
  }
  EXPECT_TRUE(saw_stop);
}

}  // namespace
}  // namespace apprentice::engine
