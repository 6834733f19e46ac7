#pragma once
// What crosses a VehicleLink: the readings a DJI-class drone reports and the commands it
// accepts. Units are SI in the world frame W of pose.h (z up); the relay driver converts from
// DJI's NED / degrees conventions at the boundary.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>

#include "core/common/ids.h"
#include "core/common/image.h"
#include "core/common/params.h"
#include "core/common/pose.h"
#include "core/common/time.h"

namespace parallax {

enum class FlightMode : std::uint8_t {
  kLanded,
  kTakingOff,
  kFlying,  // accepting virtual-stick velocity commands
  kLanding,
  kCrashed,  // a collision stopped the drone; it accepts no more commands
};

/// One telemetry sample as the drone reports it: quantised to the DJI resolution
/// (0.1 m/s, 0.1 deg, 0.1 m) and noisy. Nothing here is ground truth.
struct Telemetry {
  TimePoint stamp;
  Vec3 velocity_W_mps = Vec3::Zero();  // ground-frame velocity
  double roll_rad = 0.0;
  double pitch_rad = 0.0;  // positive = nose up
  double yaw_rad = 0.0;  // about +z from +x, counter-clockwise
  double height_m = 0.0;  // above the take-off point (barometric)
  double battery_percent = 100.0;
  double gimbal_pitch_down_rad = 0.0;
  FlightMode mode = FlightMode::kLanded;
};

/// A camera frame. Shared because frames fan out to odometry, depth and the recorder.
struct CameraFrame {
  TimePoint stamp;
  std::uint64_t sequence = 0;
  std::shared_ptr<const RgbImage> rgb;  // null when the link does not stream images
};

/// Virtual-stick command: ground-frame velocity plus yaw rate (DJI "GROUND" coordinate system,
/// yaw in rate mode). The drone brakes to a hover when commands stop for its timeout.
struct VelocityCommand {
  TimePoint stamp;
  Vec3 velocity_W_mps = Vec3::Zero();
  double yaw_rate_radps = 0.0;  // counter-clockwise positive
};

enum class VehicleAction : std::uint8_t { kTakeOff, kLand, kHover };

enum class LinkStatus : std::uint8_t { kConnecting, kConnected, kDegraded, kLost };

inline constexpr std::array<std::pair<std::string_view, LinkStatus>, 4> kLinkStatusNames{{
    {"connecting", LinkStatus::kConnecting},
    {"connected", LinkStatus::kConnected},
    {"degraded", LinkStatus::kDegraded},
    {"lost", LinkStatus::kLost},
}};
inline std::string_view linkStatusName(LinkStatus s) { return enumName<LinkStatus>(s, kLinkStatusNames); }

struct LinkState {
  LinkStatus status = LinkStatus::kConnecting;
  TimePoint last_message;
  std::uint64_t commands_sent = 0;
  std::uint64_t commands_dropped = 0;  // e.g. above the accepted command rate
};

/// Something the drone reports once: a collision, a refused command, a mode change.
struct VehicleEvent {
  enum class Kind : std::uint8_t { kCollision, kCommandRejected, kModeChanged, kLowBattery };
  TimePoint stamp;
  Kind kind = Kind::kModeChanged;
  std::string detail;
};

}  // namespace parallax
