#pragma once
// The choices a mission is built with, named once for the command line, the config, the log
// and the summary.

#include <array>
#include <cstdint>
#include <string_view>
#include <utility>

namespace parallax::mission {

/// Where depth comes from. Only kPairs is available on a real drone; the oracle and the shadow
/// (the oracle flies, the pairs' depth is scored beside it) are the simulator's laboratory.
enum class DepthSource : std::uint8_t { kOracle, kPairs, kShadow };
inline constexpr std::array<std::pair<std::string_view, DepthSource>, 3> kDepthSourceNames{
    {{"oracle", DepthSource::kOracle}, {"pairs", DepthSource::kPairs}, {"shadow", DepthSource::kShadow}}};

/// Where poses come from: kVio is the real drone's; the shadow flies the oracle and scores a
/// VIO beside it.
enum class OdometrySource : std::uint8_t { kOracle, kVio, kShadow };
inline constexpr std::array<std::pair<std::string_view, OdometrySource>, 3> kOdometrySourceNames{
    {{"oracle", OdometrySource::kOracle}, {"vio", OdometrySource::kVio}, {"shadow", OdometrySource::kShadow}}};

/// How several drones share the work: the paper's base node, or RACER's pairwise scheme (the
/// baseline). One drone has neither.
enum class FleetScheme : std::uint8_t { kBaseNode, kRacer };
inline constexpr std::array<std::pair<std::string_view, FleetScheme>, 2> kFleetSchemeNames{
    {{"base", FleetScheme::kBaseNode}, {"racer", FleetScheme::kRacer}}};

}  // namespace parallax::mission
