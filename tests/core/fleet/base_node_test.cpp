// The base node (core/fleet/base_node.h) steering drones it sees only through FleetMember:
// cells split between the drones, taken targets and paths shared, a paused or silent drone's
// cells kept for handover_after_s and then given to the others.
#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "core/exploration/exploration_map.h"
#include "core/fleet/base_node.h"
#include "tests/support/room_map.h"

namespace parallax::fleet {
namespace {

TimePoint at(double s) { return TimePoint{} + fromSeconds(s); }

// A drone's mission as the fleet sees it: set by the test, recording what the node gave it.
class FakeMember final : public FleetMember {
 public:
  FakeMember(UavId uav, const Vec3& position) : uav_(uav), position_(position) {}

  UavId uav() const override { return uav_; }
  MemberPhase memberPhase() const override { return phase; }
  std::optional<Vec3> position() const override { return position_; }
  bool paused() const override { return is_paused; }
  std::optional<TimePoint> lastTelemetry() const override { return telemetry_stamp; }
  const std::optional<planning::GroundRegion>& region() const override { return operator_region; }
  int targetFrontier() const override { return target; }
  trajectory::PredictedPath predictedPath() const override {
    trajectory::PredictedPath p;
    p.uav = uav_;
    p.rest_position = position_;
    return p;
  }
  void setAssigned(std::optional<std::set<int>> frontiers) override { assigned = std::move(frontiers); }
  void setTaken(std::set<int> frontiers) override { taken = std::move(frontiers); }
  void setNeighbours(trajectory::PredictedPaths paths) override { neighbours = std::move(paths); }
  void updateNeighbour(const trajectory::PredictedPath& path) override { updated.push_back(path); }
  void setPathListener(std::function<void(const trajectory::PredictedPath&)> l) override { path_listener = std::move(l); }
  void setDepthListener(std::function<void(const perception::DepthResult&)>) override {}

  MemberPhase phase = MemberPhase::kExploring;
  bool is_paused = false;
  std::optional<TimePoint> telemetry_stamp;
  std::optional<planning::GroundRegion> operator_region;
  int target = -1;

  std::optional<std::set<int>> assigned;
  std::set<int> taken;
  trajectory::PredictedPaths neighbours;
  trajectory::PredictedPaths updated;  // by updateNeighbour
  std::function<void(const trajectory::PredictedPath&)> path_listener;

 private:
  UavId uav_;
  Vec3 position_;
};

class BaseNodeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { room_ = std::make_unique<exploration::ExplorationMap>(test::lookedAroundRoom()); }
  static void TearDownTestSuite() { room_.reset(); }
  static inline std::unique_ptr<exploration::ExplorationMap> room_;

  FakeMember west_{0, Vec3(0.8, 2.0, 1.2)};
  FakeMember east_{1, Vec3(5.2, 2.0, 1.2)};

  BaseNode node(const BaseNodeParams& params = {}) { return BaseNode(*room_, {west_, east_}, params); }
};

TEST_F(BaseNodeTest, SplitsTheCellsBetweenTheDronesAndSharesTheirPaths) {
  ASSERT_FALSE(room_->hgrid().relevantCells().empty());
  BaseNode base = node();
  base.tick(at(1.0));
  ASSERT_TRUE(west_.assigned && east_.assigned);
  EXPECT_FALSE(west_.assigned->empty() && east_.assigned->empty());
  int owned = 0;
  for (const int owner : base.cellOwner()) owned += owner >= 0;
  EXPECT_GT(owned, 0);
  EXPECT_EQ(base.assignments().size(), 1u);
  // Each sees the other's path, not its own.
  ASSERT_EQ(west_.neighbours.size(), 1u);
  EXPECT_EQ(west_.neighbours.front().uav, 1);
  ASSERT_EQ(east_.neighbours.size(), 1u);
  EXPECT_EQ(east_.neighbours.front().uav, 0);
}

TEST_F(BaseNodeTest, ATargetBelongsToOneDroneAndTheLowerIdKeepsAShared) {
  BaseNode base = node();
  west_.target = 7;
  east_.target = 7;
  base.tick(at(1.0));
  EXPECT_FALSE(west_.taken.contains(7));  // drone 0 keeps it
  EXPECT_TRUE(east_.taken.contains(7));
  east_.target = 9;
  base.tick(at(1.1));
  EXPECT_TRUE(west_.taken.contains(9));
  EXPECT_FALSE(west_.taken.contains(7));
  EXPECT_TRUE(east_.taken.contains(7)) << "drone 0 still visits it";
  EXPECT_FALSE(east_.taken.contains(9));
}

TEST_F(BaseNodeTest, APausedDroneKeepsItsCellsForTheHandoverTimeThenLosesThem) {
  BaseNodeParams params;
  params.handover_after_s = 10.0;
  BaseNode base = node(params);
  west_.is_paused = true;
  base.tick(at(1.0));
  EXPECT_TRUE(west_.assigned.has_value()) << "a paused drone keeps its cells at first";
  base.tick(at(10.5));
  EXPECT_TRUE(west_.assigned.has_value());
  base.tick(at(11.5));
  EXPECT_FALSE(west_.assigned.has_value()) << "paused 10.5 s: its cells go to the others";
  ASSERT_TRUE(east_.assigned.has_value());
  for (const int owner : base.cellOwner()) EXPECT_NE(owner, 0);
  // Resumed: it gets cells again.
  west_.is_paused = false;
  base.tick(at(12.5));
  EXPECT_TRUE(west_.assigned.has_value());
}

TEST_F(BaseNodeTest, ASilentDroneCountsFromItsLastTelemetry) {
  BaseNodeParams params;
  params.handover_after_s = 5.0;
  params.silent_after_s = 1.0;
  BaseNode base = node(params);
  west_.telemetry_stamp = at(0.5);
  east_.telemetry_stamp = at(6.9);
  base.tick(at(7.0));  // west silent since 0.5 s: 6.5 s > 5 s
  EXPECT_FALSE(west_.assigned.has_value());
  EXPECT_TRUE(east_.assigned.has_value());
}

TEST_F(BaseNodeTest, DronesNotExploringGetNoCells) {
  BaseNode base = node();
  west_.phase = MemberPhase::kOnGround;
  east_.phase = MemberPhase::kLeaving;
  base.tick(at(1.0));
  EXPECT_FALSE(west_.assigned.has_value());
  EXPECT_FALSE(east_.assigned.has_value());
  for (const int owner : base.cellOwner()) EXPECT_EQ(owner, -1);
}

TEST_F(BaseNodeTest, ANewPathOfOneDroneReachesTheOthersAtOnce) {
  BaseNode base = node();
  ASSERT_TRUE(west_.path_listener && east_.path_listener) << "the node listens to every drone's new paths";
  trajectory::PredictedPath moved = west_.predictedPath();
  moved.rest_position = Vec3(1.5, 1.0, 1.0);
  west_.path_listener(moved);
  ASSERT_EQ(east_.updated.size(), 1u);
  EXPECT_EQ(east_.updated.front().uav, 0);
  EXPECT_TRUE(east_.updated.front().rest_position.isApprox(Vec3(1.5, 1.0, 1.0)));
  EXPECT_TRUE(west_.updated.empty()) << "not back to the drone that sent it";
}

}  // namespace
}  // namespace parallax::fleet
