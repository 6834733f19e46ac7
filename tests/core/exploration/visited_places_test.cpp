#include "core/exploration/visited_places.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace parallax::exploration {
namespace {

FrontierPlace place(double x, double y, double z, const Vec3& normal = Vec3::UnitX()) {
  return {Vec3(x, y, z), normal.normalized()};
}

TEST(VisitedPlacesTest, CountsPairsAtFrontiersWithinTheRadiusThatFaceTheSameWay) {
  VisitedPlaces visited(0.5, 45.0);
  visited.add(place(1.0, 0.0, 1.0));
  visited.add(place(1.3, 0.2, 1.0));                       // 0.36 m away
  visited.add(place(1.0, 0.0, 1.4, Vec3(1.0, 0.8, 0.0)));  // 39 degrees off
  EXPECT_EQ(visited.pairsAt(place(1.1, 0.1, 1.1)), 3);
  EXPECT_EQ(visited.size(), 3u);
}

TEST(VisitedPlacesTest, AFrontierFurtherAwayOrFacingAnotherWayIsAnotherPlace) {
  VisitedPlaces visited(0.5, 45.0);
  for (int i = 0; i < 3; ++i) visited.add(place(1.0, 0.0, 1.0));
  EXPECT_EQ(visited.pairsAt(place(1.0, 0.6, 1.0)), 0);                      // 0.6 m along the wall
  EXPECT_EQ(visited.pairsAt(place(1.0, 0.0, 1.0, -Vec3::UnitX())), 0);      // the wall's other side
  EXPECT_EQ(visited.pairsAt(place(1.0, 0.0, 1.0, Vec3(1.0, 1.2, 0.0))), 0); // 50 degrees off
  EXPECT_EQ(visited.pairsAt(place(1.0, 0.0, 1.0)), 3);
}

TEST(VisitedPlacesTest, ARadiusOfZeroTurnsTheCountOff) {
  VisitedPlaces visited(0.0, 45.0);
  for (int i = 0; i < 5; ++i) visited.add(place(1.0, 0.0, 1.0));
  EXPECT_EQ(visited.pairsAt(place(1.0, 0.0, 1.0)), 0);
}

TEST(VisitedPlacesTest, InvalidLimitsAreRejected) {
  EXPECT_THROW(VisitedPlaces(-0.1, 45.0), std::exception);
  EXPECT_THROW(VisitedPlaces(0.5, 200.0), std::exception);
}

}  // namespace
}  // namespace parallax::exploration
