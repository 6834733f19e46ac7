#pragma once
// A connected link that takes every command and brings nothing: for parts that only send.

#include "core/common/vehicle_link.h"

namespace parallax::test {

class NullLink final : public VehicleLink {
 public:
  UavId uavId() const override { return 0; }
  LinkState linkState() const override { return {LinkStatus::kConnected, {}, 0, 0}; }
  void poll(LinkInbox&) override {}
  void send(const VelocityCommand&) override {}
  void send(VehicleAction) override {}
  void requestStill(std::uint64_t) override {}
  void takeStills(std::vector<CameraFrame>&) override {}
};

}  // namespace parallax::test
