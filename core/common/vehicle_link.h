#pragma once
// The boundary between the mission and one drone. Implemented by the simulator
// (drivers/sim) and by the DJI mobile relay (drivers/relay).
//
// Pull model: the owner calls poll() from its own thread and receives everything that arrived
// since the previous call, in arrival order. This keeps lockstep runs deterministic and lets a
// network link fill a queue on its IO thread.
//
// Stills: a pair's views need the camera's full resolution, which the video stream does not
// carry (DJI streams 1280x720 at most, below the photo's). requestStill() asks for the still of
// a stream frame; takeStills() hands out the answers, apart from poll() so that whoever asked
// (the depth requests) takes them. The simulator answers at once, a relay when its phone has
// sent the full-size frame it kept.
//
// Thread contract: thread-compatible (one owner).

#include <cstdint>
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
  /// Asks for the full-resolution still of stream frame `sequence`. Each request is answered
  /// at most once (a lost one never), by a CameraFrame with that sequence; one without an
  /// image says the still cannot be had (the frame is too old).
  virtual void requestStill(std::uint64_t sequence) = 0;
  /// Appends the stills answered since the last call.
  virtual void takeStills(std::vector<CameraFrame>& stills) = 0;
};

}  // namespace parallax
