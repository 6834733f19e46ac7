#pragma once
// A simulated radio between drones for the distributed baseline: every message between two
// drones waits for the link (bandwidth, in order), then for the latency, or is lost.
// Deterministic: losses come from a seeded generator, in send order.
//
// Thread contract: thread-compatible.

#include <cstdint>
#include <deque>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "core/common/params.h"
#include "core/common/time.h"

namespace parallax::fleet {

struct ChannelParams {
  double latency_s = 0.05;                  // one way
  double bandwidth_bytes_per_s = 4.0e6;     // per directed link (a Wi-Fi mesh between drones)
  double loss_probability = 0.02;
  std::uint64_t seed = 1;

  void visit(ParamVisitor& v);
  void validate() const;
};

struct ChannelStats {
  std::uint64_t sent = 0;
  std::uint64_t lost = 0;
  std::uint64_t delivered = 0;
  double bytes_sent = 0.0;
};

template <typename Message>
class SimChannel {
 public:
  explicit SimChannel(const ChannelParams& params) : params_(params), rng_(params.seed) { validateParams(params_); }

  void send(TimePoint now, int from, int to, Message message, double size_bytes) {
    ++stats_.sent;
    stats_.bytes_sent += size_bytes;
    TimePoint& free_at = link_free_at_[{from, to}];
    const TimePoint start = std::max(now, free_at);
    free_at = start + fromSeconds(size_bytes / params_.bandwidth_bytes_per_s);
    if (std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < params_.loss_probability) {
      ++stats_.lost;
      return;
    }
    in_flight_.push_back({free_at + fromSeconds(params_.latency_s), to, from, std::move(message)});
  }

  /// Messages for `to` that have arrived by `now`, as (sender, message), in arrival order.
  std::vector<std::pair<int, Message>> receive(TimePoint now, int to) {
    std::vector<std::pair<int, Message>> out;
    for (auto it = in_flight_.begin(); it != in_flight_.end();) {
      if (it->to == to && it->arrival <= now) {
        out.emplace_back(it->from, std::move(it->message));
        it = in_flight_.erase(it);
        ++stats_.delivered;
      } else {
        ++it;
      }
    }
    return out;
  }

  const ChannelStats& stats() const { return stats_; }

 private:
  struct InFlight {
    TimePoint arrival;
    int to = 0;
    int from = 0;
    Message message;
  };
  ChannelParams params_;
  std::mt19937_64 rng_;
  std::map<std::pair<int, int>, TimePoint> link_free_at_;
  std::deque<InFlight> in_flight_;
  ChannelStats stats_;
};

}  // namespace parallax::fleet
