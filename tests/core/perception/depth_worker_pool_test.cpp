#include "core/perception/depth_worker_pool.h"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>

namespace parallax::perception {
namespace {

/// Answers each request with its id; optionally holds inside submit() until `gate` opens, and
/// records how many calls were inside at once.
struct Gate {
  std::mutex m;
  std::condition_variable cv;
  int inside = 0, most_inside = 0;
  bool open = false;
};

class FakeEstimator final : public DepthEstimator {
 public:
  explicit FakeEstimator(Gate* gate = nullptr) : gate_(gate) {}
  std::string_view name() const override { return "fake"; }
  void submit(const DepthRequest& request) override {
    if (gate_) {
      std::unique_lock lock(gate_->m);
      gate_->most_inside = std::max(gate_->most_inside, ++gate_->inside);
      if (gate_->inside >= 2) gate_->open = true;
      gate_->cv.notify_all();
      // Held until a second job is inside too (or 5 s pass: the failure case, never a hang).
      gate_->cv.wait_for(lock, std::chrono::seconds(5), [&] { return gate_->open; });
      --gate_->inside;
    }
    DepthResult r;
    r.request_id = request.id;
    r.uav = request.uav;
    r.status = DepthStatus::kOk;
    r.depth = DepthImage(1, 1, 1, float(request.id));
    done_.push_back(r);
  }
  std::vector<DepthResult> takeResults() override { return std::exchange(done_, {}); }

 private:
  Gate* gate_;
  std::vector<DepthResult> done_;
};

DepthRequest request(std::uint64_t id, UavId uav = 0) {
  DepthRequest r;
  r.id = id;
  r.uav = uav;
  return r;
}

TEST(DepthWorkerPoolTest, ResultsComeInOrderAtTheNextCallWithoutLatency) {
  SimClock clock;
  DepthWorkerPool pool(clock, DepthPoolParams{});
  FakeEstimator inner;
  auto client = pool.wrap(inner);
  for (std::uint64_t id = 1; id <= 5; ++id) client->submit(request(id));
  const auto results = client->takeResults();
  ASSERT_EQ(results.size(), 5u);
  for (std::size_t i = 0; i < results.size(); ++i) EXPECT_EQ(results[i].request_id, i + 1);
  EXPECT_TRUE(client->takeResults().empty());
}

TEST(DepthWorkerPoolTest, AResultWaitsForItsLatencyInMissionTime) {
  SimClock clock;
  DepthWorkerPool pool(clock, DepthPoolParams{.threads = 2, .result_latency_s = 0.5});
  FakeEstimator inner;
  auto client = pool.wrap(inner);
  client->submit(request(7));
  clock.advance(fromSeconds(0.2));
  EXPECT_TRUE(client->takeResults().empty()) << "finished or not, it is not due yet: runs are reproducible";
  client->submit(request(8));
  clock.advance(fromSeconds(0.3));
  const auto first = client->takeResults();
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].request_id, 7u);
  clock.advance(fromSeconds(0.2));
  const auto second = client->takeResults();
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].request_id, 8u);
}

TEST(DepthWorkerPoolTest, TwoDronesPairsAreEstimatedAtTheSameTime) {
  SimClock clock;
  DepthWorkerPool pool(clock, DepthPoolParams{.threads = 2});
  Gate gate;
  FakeEstimator a(&gate), b(&gate);
  auto ca = pool.wrap(a), cb = pool.wrap(b);
  ca->submit(request(1, 0));
  cb->submit(request(2, 1));
  EXPECT_EQ(ca->takeResults().size(), 1u);
  EXPECT_EQ(cb->takeResults().size(), 1u);
  EXPECT_EQ(gate.most_inside, 2) << "the two drones' jobs ran concurrently";
}

TEST(DepthWorkerPoolTest, OneDronesJobsNeverOverlap) {
  SimClock clock;
  DepthWorkerPool pool(clock, DepthPoolParams{.threads = 2});
  Gate gate;
  gate.open = true;  // nobody is held: only concurrency of one estimator would show
  FakeEstimator inner(&gate);
  auto client = pool.wrap(inner);
  for (std::uint64_t id = 1; id <= 20; ++id) client->submit(request(id));
  EXPECT_EQ(client->takeResults().size(), 20u);
  EXPECT_EQ(gate.most_inside, 1) << "an estimator is thread-compatible, not thread-safe";
}

/// Throws on the requests it is told to, as OpenCV or Ceres may inside an estimator.
class ThrowingEstimator final : public DepthEstimator {
 public:
  explicit ThrowingEstimator(std::uint64_t throw_on) : throw_on_(throw_on) {}
  std::string_view name() const override { return "throwing"; }
  void submit(const DepthRequest& request) override {
    if (request.id == throw_on_) throw std::runtime_error("degenerate pair");
    inner_.submit(request);
  }
  std::vector<DepthResult> takeResults() override { return inner_.takeResults(); }

 private:
  std::uint64_t throw_on_;
  FakeEstimator inner_;
};

TEST(DepthWorkerPoolTest, AnEstimatorsExceptionFailsItsRequestAloneAndTheStrandGoesOn) {
  SimClock clock;
  DepthWorkerPool pool(clock, DepthPoolParams{.threads = 2});
  ThrowingEstimator inner(2);
  auto client = pool.wrap(inner);
  for (std::uint64_t id = 1; id <= 3; ++id) client->submit(request(id));
  const auto results = client->takeResults();
  ASSERT_EQ(results.size(), 3u);
  EXPECT_TRUE(results[0].ok());
  EXPECT_EQ(results[1].status, DepthStatus::kError);
  EXPECT_NE(results[1].detail.find("degenerate pair"), std::string::npos) << results[1].detail;
  EXPECT_TRUE(results[2].ok());
}

}  // namespace
}  // namespace parallax::perception
