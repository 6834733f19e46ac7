#include "core/perception/depth_worker_pool.h"

#include <algorithm>
#include <exception>

namespace parallax::perception {

void DepthPoolParams::visit(ParamVisitor& v) {
  v.value("threads", threads, ParamRange::between(1, 64));
  v.value("result_latency_s", result_latency_s, ParamRange::nonNegative());
}

void DepthPoolParams::validate() const {}

/// One drone's estimator on the pool: its jobs run one at a time, in order (a strand).
class DepthWorkerPool::Client final : public DepthEstimator {
 public:
  Client(DepthWorkerPool& pool, DepthEstimator& inner) : pool_(pool), inner_(inner) {}
  ~Client() override { drain(); }  // a queued or running job refers to this client
  std::string_view name() const override { return inner_.name(); }
  bool wantsStills() const override { return inner_.wantsStills(); }

  void submit(const DepthRequest& request) override {
    std::unique_lock lock(mutex_);
    pending_.push_back({request.id, pool_.clock_.now() + fromSeconds(pool_.params_.result_latency_s), false});
    waiting_.push_back(request);
    if (running_) return;  // the strand's worker picks it up
    running_ = true;
    DepthRequest next = std::move(waiting_.front());
    waiting_.pop_front();
    lock.unlock();
    pool_.enqueue({this, std::move(next)});
  }

  std::vector<DepthResult> takeResults() override {
    const TimePoint now = pool_.clock_.now();
    std::unique_lock lock(mutex_);
    // Every request due by now must be finished: wait for the strand to get there.
    auto due = [&] {
      for (const Pending& p : pending_)
        if (p.due <= now && !p.finished) return false;
      return true;
    };
    finished_cv_.wait(lock, due);
    std::vector<DepthResult> out;
    while (!pending_.empty() && pending_.front().due <= now && pending_.front().finished) {
      const std::uint64_t id = pending_.front().id;
      pending_.pop_front();
      auto it = std::find_if(results_.begin(), results_.end(), [&](const DepthResult& r) { return r.request_id == id; });
      while (it != results_.end()) {  // the estimator may answer one request with several results
        out.push_back(std::move(*it));
        results_.erase(it);
        it = std::find_if(results_.begin(), results_.end(), [&](const DepthResult& r) { return r.request_id == id; });
      }
    }
    return out;
  }

  /// On a worker: runs one request, then the strand's next one if any.
  void run(DepthRequest request) {
    while (true) {
      std::vector<DepthResult> done;
      try {
        inner_.submit(request);  // the strand guarantees one job at a time on `inner_`
        done = inner_.takeResults();
      } catch (const std::exception& e) {
        // An estimator's error fails its request alone; the mission goes on.
        done = {DepthResult::failed(request, DepthStatus::kError, std::string("the estimator failed: ") + e.what())};
      }
      std::unique_lock lock(mutex_);
      for (Pending& p : pending_)
        if (p.id == request.id) p.finished = true;
      for (DepthResult& r : done) results_.push_back(std::move(r));
      finished_cv_.notify_all();
      if (waiting_.empty()) {
        running_ = false;
        return;
      }
      request = std::move(waiting_.front());
      waiting_.pop_front();
    }
  }

  /// Blocks until this client's jobs are done.
  void drain() {
    std::unique_lock lock(mutex_);
    finished_cv_.wait(lock, [&] { return !running_; });
  }

 private:
  struct Pending {
    std::uint64_t id;
    TimePoint due;
    bool finished;
  };
  DepthWorkerPool& pool_;
  DepthEstimator& inner_;
  std::mutex mutex_;
  std::condition_variable finished_cv_;
  std::deque<Pending> pending_;
  std::deque<DepthRequest> waiting_;
  std::vector<DepthResult> results_;
  bool running_ = false;
};

DepthWorkerPool::DepthWorkerPool(const Clock& clock, const DepthPoolParams& params) : clock_(clock), params_(params) {
  validateParams(params_);
  for (int i = 0; i < params_.threads; ++i) workers_.emplace_back([this](std::stop_token stop) { work(stop); });
}

DepthWorkerPool::~DepthWorkerPool() {
  for (auto& w : workers_) w.request_stop();
  wake_.notify_all();
  workers_.clear();  // joins
}

std::unique_ptr<DepthEstimator> DepthWorkerPool::wrap(DepthEstimator& inner) { return std::make_unique<Client>(*this, inner); }

void DepthWorkerPool::enqueue(Job job) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(job));
  }
  wake_.notify_one();
}

void DepthWorkerPool::work(std::stop_token stop) {
  while (true) {
    std::unique_lock lock(mutex_);
    if (!wake_.wait(lock, stop, [&] { return !queue_.empty(); })) return;
    Job job = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    job.client->run(std::move(job.request));
  }
}

}  // namespace parallax::perception
