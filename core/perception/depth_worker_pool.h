#pragma once
// Depth estimation for several drones at once (the base node's pair dispatch): a pool of worker
// threads runs each drone's estimator behind the DepthEstimator interface, so that the pairs of
// several drones are processed concurrently while the mission goes on.
//
// Deterministic in lockstep: a result is handed out by the first takeResults() at or after
// `result_latency_s` of mission time since its request was submitted; if its job has not
// finished by then, takeResults() waits for it. The mission therefore sees the same results
// at the same ticks whatever the machine's speed — only the wall time changes. With latency 0
// a result comes at the next takeResults(), as from the estimator alone; a latency (the time a
// ground station takes for a pair, about 1 s for MASt3R on a GPU) lets the work overlap the
// flight.
//
// Each drone's estimator is used by one job at a time, in submission order (estimators are
// thread-compatible, not thread-safe); different drones' jobs run in parallel.
//
// Thread contract: wrap() and each client's submit()/takeResults() from the mission thread.

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "core/common/clock.h"
#include "core/common/params.h"
#include "core/perception/depth_estimator.h"

namespace parallax::perception {

struct DepthPoolParams {
  int threads = 2;                // the machine's cores
  double result_latency_s = 0.0;  // mission time from a request to its result

  void visit(ParamVisitor& v);
  void validate() const;
};

class DepthWorkerPool {
 public:
  DepthWorkerPool(const Clock& clock, const DepthPoolParams& params);
  ~DepthWorkerPool();
  DepthWorkerPool(const DepthWorkerPool&) = delete;
  DepthWorkerPool& operator=(const DepthWorkerPool&) = delete;

  /// A DepthEstimator that runs `inner` on the pool. `inner` and the pool must outlive it (its
  /// destructor waits for its last job).
  std::unique_ptr<DepthEstimator> wrap(DepthEstimator& inner);

 private:
  class Client;
  struct Job {
    Client* client;
    DepthRequest request;
  };
  void work(std::stop_token stop);
  void enqueue(Job job);

  const Clock& clock_;
  DepthPoolParams params_;
  std::mutex mutex_;
  std::condition_variable_any wake_;
  std::deque<Job> queue_;
  std::vector<std::jthread> workers_;
};

}  // namespace parallax::perception
