#pragma once
// The boundary between the mission and one drone. Implemented by the simulator
// (drivers/sim) and by the DJI mobile relay (drivers/relay).
//
// Pull model: the owner calls poll() from its own thread and receives everything that arrived
// since the previous call, in arrival order. This keeps lockstep runs deterministic and lets a
// network link fill a queue on its IO thread.
//
// Thread contract: thread-compatible (one owner).

#include <vector>

#include "core/common/messages.h"

namespace parallax {

struct LinkInbox {
  std::vector<Telemetry> telemetry;
  std::vector<CameraFrame> frames;
  std::vector<VehicleEvent> events;
  void clear() {
    telemetry.clear();
    frames.clear();
    events.clear();
  }
};

class VehicleLink {
 public:
  virtual ~VehicleLink() = default;
  virtual UavId uavId() const = 0;
  virtual LinkState linkState() const = 0;
  /// Appends what arrived since the last poll.
  virtual void poll(LinkInbox& inbox) = 0;
  virtual void send(const VelocityCommand& command) = 0;
  virtual void send(VehicleAction action) = 0;
};

}  // namespace parallax
