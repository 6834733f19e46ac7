#include "core/record/mission_summary.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/params.h"
#include "core/eval/metrics.h"

namespace parallax::record {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - double(i);
  return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v.back();
}

nlohmann::json medianAndP95(const std::vector<double>& v) {
  return nlohmann::json{{"median", percentile(v, 0.5)}, {"p95", percentile(v, 0.95)}};
}

nlohmann::json alignmentJson(const std::vector<exploration::IntegrationTiming>& integrations) {
  int applied = 0;
  std::vector<double> moved, scale_change;
  for (const auto& t : integrations) {
    if (!t.alignment.applied) continue;
    ++applied;
    moved.push_back(t.alignment.translation_m.norm());
    scale_change.push_back(std::abs(t.alignment.scale - 1.0));
  }
  return {{"applied", applied}, {"translation_m", medianAndP95(moved)}, {"scale_change", medianAndP95(scale_change)}};
}

nlohmann::json depthFailuresJson(const std::map<perception::DepthStatus, int>& failures) {
  nlohmann::json out = nlohmann::json::object();
  int total = 0;
  for (const auto& [name, status] : perception::kDepthStatusNames) {
    if (status == perception::DepthStatus::kOk) continue;
    const auto it = failures.find(status);
    const int n = it == failures.end() ? 0 : it->second;
    out[std::string(name)] = n;
    total += n;
  }
  out["total"] = total;
  return out;
}

nlohmann::json droneRecordJson(const mission::Mission& mission, int k, bool with_alignment) {
  const mission::ExplorationAgent& agent = mission.agent(k);
  const mission::AgentRecord& r = agent.record();
  const eval::Efficiency eff = eval::efficiency(r.commanded);
  // Completed: explored with nothing reachable left, home and landed. A drone still flying at
  // the mission's time limit has not ended.
  const bool completed = r.end_reason == mission::EndReason::kExplored && r.landed && !r.crashed && agent.status().done();
  const planning::FrontiersLeft& left = r.frontiers_left;
  const bool timed_out = !agent.status().done() && r.end_reason == mission::EndReason::kNone;
  nlohmann::json out = {
      {"id", k},
      {"completed", completed},
      {"end_reason", timed_out ? std::string("time_limit")
                               : std::string(enumName<mission::EndReason>(r.end_reason, mission::kEndReasonNames))},
      {"end_detail", timed_out ? std::string("the mission's time limit came first") : r.end_detail},
      {"frontiers_left", {{"unreachable", left.unreachable}, {"unreachable_cells", left.unreachable_cells},
                          {"given_up", left.given_up}, {"given_up_cells", left.given_up_cells},
                          {"dormant", left.dormant}, {"dormant_cells", left.dormant_cells},
                          {"dormant_open", left.dormant_open}, {"dormant_open_cells", left.dormant_open_cells},
                          {"largest_dormant_open_cells", left.largest_dormant_open_cells}}},
      {"exploration_time_s", r.exploration_time_s},
      {"flight_time_s", eff.flight_time_s},
      {"path_length_m", eff.path_length_m},
      {"avg_velocity_mps", eff.avg_velocity_mps},
      {"energy", eff.energy},
      {"collisions", r.collisions},
      {"pairs", r.pairs_completed},
      {"depth_images", r.depth_images},
      {"depth_failures", depthFailuresJson(r.depth_failures)},
      {"odometry_errors", r.odometry_errors},
      {"explored_m3", r.explored_m3},
      {"plans", r.planning.size()},
      {"plan_failures", r.plan_failures},
      {"safety_stops", r.safety_stops},
      {"escapes", r.escapes},
      {"look_arounds", r.look_arounds},
      {"look_around_pairs", r.look_around_pairs},
      {"approaches", r.approaches},
      {"narrow_passages", r.narrow_passages},
      {"retraces", r.retraces},
      {"blind_stops", r.blind_stops},
      {"blind_hover_s", r.blind_hover_s},
      {"relaxed_hops", r.relaxed_hops},
      {"loop_closures", r.loop_closures},
      {"map_rebuilds", r.map_rebuilds},
      {"rebuild_ms", r.rebuild_ms},
      {"returned_home", r.returned_home},
  };
  if (with_alignment) out["alignment"] = alignmentJson(r.integration);
  return out;
}

nlohmann::json vioJson(const perception::VioStats& v) {
  const double frames = static_cast<double>(std::max<std::size_t>(1, v.frames));
  return {{"frames", v.frames},
          {"keyframes", v.keyframes},
          {"good_share", v.good_frames / frames},
          {"degraded_share", v.degraded_frames / frames},
          {"lost_share", v.lost_frames / frames},
          {"ms_per_frame", v.total_ms / frames},
          {"max_frame_ms", v.max_frame_ms},
          {"rejected_solves", v.rejected_solves},
          {"relocated_landmarks", v.relocated},
          {"recovered_landmarks", v.recovered},
          {"loop_closures", v.loop_closures},
          {"loops_refused", v.loops_refused},
          {"max_loop_shift_m", v.max_loop_shift_m}};
}

nlohmann::json mapAnchorJson(const perception::MapAnchoredOdometry& anchor) {
  const perception::MapAnchorStats& a = anchor.stats();
  const Vec3 offset = anchor.offset();
  return {{"registrations", a.registrations}, {"applied", a.applied},
          {"too_few", a.too_few},             {"gated", a.gated},
          {"points", a.points},               {"matched", a.matched},
          {"offset_m", {offset.x(), offset.y()}}, {"max_offset_m", a.max_offset_m}};
}

nlohmann::json fleetTotalsJson(const nlohmann::json& uavs) {
  // The mission ends with its last drone; distances and energy add up.
  bool completed = true;
  std::string end_reason = "explored", end_detail;
  double exploration_time = 0.0, path_length = 0.0, energy = 0.0, fov_violation = 0.0, velocity = 0.0;
  int collisions = 0;
  const double n = double(std::max<std::size_t>(1, uavs.size()));
  for (const auto& u : uavs) {
    completed = completed && u["completed"].get<bool>();
    // The mission's reason is its first drone's that did not end explored.
    if (end_reason == "explored" && u["end_reason"] != "explored") {
      end_reason = u["end_reason"];
      end_detail = (uavs.size() > 1 ? "uav " + std::to_string(u["id"].get<int>()) + ": " : std::string()) +
                   u["end_detail"].get<std::string>();
    }
    exploration_time = std::max(exploration_time, u["exploration_time_s"].get<double>());
    path_length += u["path_length_m"].get<double>();
    energy += u["energy"].get<double>();
    fov_violation += u.value("fov_violation_s", 0.0);
    velocity += u["avg_velocity_mps"].get<double>() / n;
    collisions += u["collisions"].get<int>();
  }
  if (end_reason == "explored" && !uavs.empty()) end_detail = uavs[0]["end_detail"];
  return {{"completed", completed}, {"end_reason", end_reason}, {"end_detail", end_detail},
          {"exploration_time_s", exploration_time}, {"path_length_m", path_length}, {"avg_velocity_mps", velocity},
          {"energy", energy}, {"fov_violation_s", fov_violation}, {"collisions", collisions}};
}

nlohmann::json planningTimingJson(const mission::Mission& mission) {
  std::vector<double> planning, tour, refine, search, optimise, check, frontier_update;
  for (int k = 0; k < mission.uavs(); ++k) {
    for (const auto& step : mission.agent(k).record().planning) {
      const planning::PlanningTiming& p = step.timing;
      planning.push_back(p.total_ms);
      tour.push_back(p.tour_ms);
      refine.push_back(p.refine_ms);
      search.push_back(p.search_ms);
      optimise.push_back(p.optimise_ms);
      check.push_back(p.check_ms);
    }
    for (const auto& t : mission.agent(k).record().integration) frontier_update.push_back(t.frontier_ms);
  }
  return {{"median", percentile(planning, 0.5)}, {"p95", percentile(planning, 0.95)}, {"max", percentile(planning, 1.0)},
          {"count", planning.size()},
          {"stages", {{"frontier_update_per_depth_image", medianAndP95(frontier_update)}, {"tour", medianAndP95(tour)},
                      {"refinement", medianAndP95(refine)}, {"astar", medianAndP95(search)}, {"optimisation", medianAndP95(optimise)},
                      {"check", medianAndP95(check)}}}};
}

void addFleetCoordination(const mission::Mission& mission, nlohmann::json& summary) {
  if (const fleet::BaseNode* base = mission.baseNode()) {
    std::vector<double> solve_ms;
    for (const auto& a : base->assignments()) solve_ms.push_back(a.solve_ms);
    summary["base_node"] = {{"assignments", solve_ms.size()}, {"assignment_ms", medianAndP95(solve_ms)}};
  }
  if (const fleet::DistributedFleet* racer = mission.racer()) {
    const fleet::ChannelStats& c = racer->channelStats();
    summary["racer"] = {{"interactions", racer->interactions()}, {"assignment_ms", medianAndP95(racer->solveTimesMs())},
                        {"messages_sent", c.sent}, {"messages_lost", c.lost}, {"megabytes_sent", c.bytes_sent / 1e6}};
  }
}

}  // namespace parallax::record
