// Whole missions in lockstep on a small room: the agent, the planner, the controller and the
// oracle estimators together, seconds long.

#include <gtest/gtest.h>

#include <numbers>

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "app/sim_mission.h"
#include "core/record/trajectory_files.h"
#include "core/common/errors.h"
#include "core/common/yaml_params.h"
#include "tests/support/test_scenes.h"

namespace parallax::app {
namespace {

// What a failing mission test shows: the whole summary and the drone's log.
void printSummaryAndLog(SimMission& mission) {
  std::printf("%s\n", mission.summary().dump(2).c_str());
  for (const auto& line : mission.agent().record().log) std::printf("%s\n", line.c_str());
}

AppConfig defaults() {
  return readParams<AppConfig>(ParamDocument::fromFile(std::filesystem::path(PARALLAX_TEST_RESOURCE_DIR) / "config" / "default.yaml"));
}

TEST(SimMissionTest, ExploresASmallRoomReturnsAndLandsWithoutCollision) {
  MissionOptions options;
  options.max_sim_time_s = 600.0;
  SimMission mission(defaults(), test::roomScene(), options);
  mission.run();
  const auto& s = mission.summary();
  EXPECT_TRUE(s["completed"].get<bool>());
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_TRUE(s["uavs"][0]["returned_home"].get<bool>());
  EXPECT_GE(s["explored_fraction"].get<double>(), 0.85);
  EXPECT_GT(s["uavs"][0]["pairs"].get<int>(), 2);
  EXPECT_GT(s["path_length_m"].get<double>(), 3.0);
  EXPECT_LT(s["map"]["ahd_m"].get<double>(), 0.5);
  // Oracle odometry: the estimate is the truth up to the 20 ms ground-truth sampling.
  EXPECT_LT(s["odometry"]["ate_m"].get<double>(), 0.02);
  if (HasFailure()) printSummaryAndLog(mission);
}

TEST(SimMissionTest, AnInterruptedMissionWritesWhatItHasAndSaysSo) {
  MissionOptions options;
  options.max_sim_time_s = 600.0;
  SimMission mission(defaults(), test::roomScene(), options);
  int steps = 0;
  mission.run({}, [&steps] { return ++steps > 3; });  // Ctrl-C after three progress periods
  ASSERT_TRUE(mission.interrupted());
  const auto& s = mission.summary();
  EXPECT_FALSE(s["completed"].get<bool>());
  EXPECT_EQ(s["end_reason"], "interrupted");
  EXPECT_LT(s["sim_time_s"].get<double>(), 600.0);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("parallax_interrupted_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  mission.writeOutputs(dir);
  for (const char* f : {"summary.json", "groundtruth.tum", "estimate.tum", "map.bt", "log.txt"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  for (const auto& e : std::filesystem::directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".part") << e.path();
  std::filesystem::remove_all(dir);
}

TEST(TrajectoryIoTest, AFullDiskIsAnErrorNamingTheFile) {
  // /dev/full takes the open and fails every write: as a full disk does when the buffer is flushed.
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::vector<eval::StampedPose> poses(10000, eval::StampedPose{1.0, Pose::Identity()});
  try {
    record::writeEstimateTum(poses, "/dev/full");
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
}

TEST(SimMissionTest, PlanningCsvHasOneRowPerStepWithItsStagesAndEffort) {
  MissionOptions options;
  options.max_sim_time_s = 60.0;
  SimMission mission(defaults(), test::roomScene(), options);
  mission.run();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("parallax_planning_csv_" + std::to_string(::getpid()));
  mission.writeOutputs(dir);
  std::ifstream f(dir / "planning.csv");
  ASSERT_TRUE(f.good());
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "sim_time_s,total_ms,tour_ms,refine_ms,search_ms,optimise_ms,check_ms,plans,expansions,outcome,frontier");
  int rows = 0, planned = 0;
  double last_time = -1.0;
  while (std::getline(f, line)) {
    std::stringstream row(line);
    std::vector<std::string> cells;
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    ASSERT_EQ(cells.size(), 11u) << line;
    const double t = std::stod(cells[0]), total = std::stod(cells[1]);
    double stages = 0.0;
    for (int k = 2; k <= 6; ++k) stages += std::stod(cells[k]);
    EXPECT_GE(t, last_time) << line;
    EXPECT_LE(stages, total + 0.01) << "stages outside the step's time: " << line;
    const std::string& outcome = cells[9];
    EXPECT_TRUE(outcome == "ok" || outcome == "unchanged" || outcome == "relaxed" || outcome == "kept_flight" ||
                outcome == "no_frontier" || outcome == "no_reachable_target" || outcome == "all_taken")
        << line;
    if (outcome == "ok" || outcome == "relaxed" || outcome == "kept_flight") {
      EXPECT_GE(std::stoi(cells[7]), 1) << "a trajectory without a plan: " << line;
      ++planned;
    }
    last_time = t;
    ++rows;
  }
  EXPECT_EQ(rows, mission.summary()["planning_ms"]["count"].get<int>());
  EXPECT_GT(planned, 0);

  // 60 s do not explore the room: unexplored.ply lists what is left.
  ASSERT_LT(mission.summary()["explored_fraction"].get<double>(), 1.0);
  std::ifstream ply(dir / "unexplored.ply");
  int vertices = -1;
  for (std::string header; std::getline(ply, header) && header != "end_header";) {
    if (header.starts_with("element vertex ")) vertices = std::stoi(header.substr(15));
  }
  EXPECT_GT(vertices, 0);
  std::filesystem::remove_all(dir);
}

TEST(SimMissionTest, SkyInTheOracleDepthIsFreeSpaceUpToTheRayLength) {
  // An open field: after the take-off pair, the view above the horizon sees no surface. As a
  // depth camera's missing returns in FUEL, it clears space up to the ray length; as "no
  // estimate" it leaves it unknown.
  auto knownAfterTakeOff = [](bool no_return_is_free) {
    AppConfig config = defaults();
    config.oracle.depth.no_return_is_free = no_return_is_free;
    MissionOptions options;
    options.max_sim_time_s = 3.0;
    SimMission mission(config, test::boxScene(Vec3(4, -1, 0), Vec3(5, 1, 1)), options);
    mission.run();
    EXPECT_GE(mission.agent().record().depth_images, 1);
    return mission.map().map().knownVolume();
  };
  const double free_sky = knownAfterTakeOff(true), unknown_sky = knownAfterTakeOff(false);
  EXPECT_GT(free_sky, 1.5 * unknown_sky) << free_sky << " m^3 against " << unknown_sky << " m^3";
}

// A room mission of `seconds` on depth estimated from the pairs' images.
MissionOptions pairDepth(double seconds) {
  MissionOptions options;
  options.max_sim_time_s = seconds;
  options.depth = mission::DepthSource::kPairs;
  return options;
}

// The stream pairs among a mission's depth requests.
long streamPairs(const SimMission& mission) {
  const auto snapshot = mission.snapshot();
  return std::count_if(snapshot->flown_pairs.begin(), snapshot->flown_pairs.end(),
                       [](const auto& p) { return p->kind == perception::PairKind::kPeriodic; });
}

TEST(SimMissionTest, ExploresTheRoomOnDepthEstimatedFromThePairsImages) {
  // The full depth pipeline: rendered frames at the two viewpoints, DIS flow, triangulation
  // with the (oracle) poses, gating, insertion; and, with estimated depth, frames of the stream
  // 0.5 m apart as pairs too (perception.stream_pair_spacing_m). The room's walls are textured
  // throughout. Gaps the matcher leaves (occlusion edges, grazing surfaces) keep small
  // frontiers alive, so the mission is cut at 150 s rather than run to completion.
  SimMission mission(defaults(), test::roomScene(), pairDepth(150.0));
  mission.run();
  const auto& s = mission.summary();
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_GE(s["explored_fraction"].get<double>(), 0.85);
  EXPECT_GE(s["uavs"][0]["pairs"].get<int>(), 2);
  EXPECT_GE(streamPairs(mission), 20);
  EXPECT_LT(s["map"]["ahd_m"].get<double>(), 0.15);
  EXPECT_GT(s["map"]["at"]["tau_0.10"]["acc"].get<double>(), 0.9);  // estimated surfaces lie on the real ones
  EXPECT_FALSE(s.contains("map_aligned")) << "the oracle's map is in the true frame already";
  // The headline is τ = 0.2 m (docs/metrics.md); this test's thresholds were measured at 0.1 m.
  EXPECT_EQ(s["map"]["tau_m"].get<double>(), 0.2);
  EXPECT_GE(s["map"]["acc"].get<double>(), s["map"]["at"]["tau_0.10"]["acc"].get<double>());
  std::printf("room, depth from pairs, 150 s: explored %.1f %%, AHD %.3f m, ACC %.3f, COV %.3f, %d planned pairs, %ld stream pairs\n",
              100.0 * s["explored_fraction"].get<double>(), s["map"]["ahd_m"].get<double>(), s["map"]["at"]["tau_0.10"]["acc"].get<double>(),
              s["map"]["at"]["tau_0.10"]["cov"].get<double>(), s["uavs"][0]["pairs"].get<int>(), streamPairs(mission));
  if (HasFailure()) printSummaryAndLog(mission);
}

TEST(SimMissionTest, AStartFacingAWallExploresAfterTheLookAround) {
  // The room with the drone facing its west wall 1 m away: the take-off pair sees only that.
  sim::Scene scene = test::roomScene();
  scene.starts.front().yaw_rad = std::numbers::pi;
  MissionOptions options;
  options.max_sim_time_s = 600.0;
  AppConfig without = defaults();
  without.agent.look_around.at_take_off = false;
  without.agent.look_around.when_stranded = false;
  SimMission blind(without, scene, options);
  blind.run();
  SimMission scanned(defaults(), scene, options);
  scanned.run();
  const auto& b = blind.summary();
  const auto& s = scanned.summary();
  std::printf("start facing a wall: explored %.1f %% without the look-around (%s), %.1f %% with it\n",
              100.0 * b["explored_fraction"].get<double>(), b["end_reason"].get<std::string>().c_str(),
              100.0 * s["explored_fraction"].get<double>());
  EXPECT_EQ(s["uavs"][0]["look_around_pairs"].get<int>(), 5);
  EXPECT_GE(s["explored_fraction"].get<double>(), 0.85);
  EXPECT_GT(s["explored_fraction"].get<double>(), b["explored_fraction"].get<double>());
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  if (HasFailure()) printSummaryAndLog(scanned);
}

TEST(SimMissionTest, ARoomSeenThroughASlotNoDroneCanPassIsNotCalledExplored) {
  // The far room's space is unknown behind a 0.5 m slot: the mission must not end `explored`.
  MissionOptions options;
  options.max_sim_time_s = 900.0;
  SimMission mission(defaults(), test::slotScene(0.5), options);
  mission.run();
  const auto& s = mission.summary();
  const auto& u = s["uavs"][0];
  std::printf("slot: %s after %.0f s, explored %.1f %%: %s\n", u["end_reason"].get<std::string>().c_str(),
              s["sim_time_s"].get<double>(), 100.0 * s["explored_fraction"].get<double>(), u["end_detail"].get<std::string>().c_str());
  EXPECT_EQ(u["end_reason"], "frontiers_left");
  EXPECT_FALSE(s["completed"].get<bool>());
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_TRUE(u["returned_home"].get<bool>());
  if (HasFailure()) printSummaryAndLog(mission);
}

TEST(SimMissionTest, ADroneThatFlewANarrowWayInFliesItBackHome) {
  // A slot that leaves the far room's corners to narrow ways only: from there the way home is
  // as narrow (a random yard once ended `no_way_home` there, hovering for the operator).
  MissionOptions options;
  options.max_sim_time_s = 1500.0;
  SimMission mission(defaults(), test::slotScene(0.8), options);
  mission.run();
  const auto& s = mission.summary();
  const auto& u = s["uavs"][0];
  std::printf("narrow slot: %s after %.0f s, explored %.1f %%, %d narrow passages: %s\n", u["end_reason"].get<std::string>().c_str(),
              s["sim_time_s"].get<double>(), 100.0 * s["explored_fraction"].get<double>(), u["narrow_passages"].get<int>(),
              u["end_detail"].get<std::string>().c_str());
  const auto& log = mission.agent().record().log;
  EXPECT_TRUE(std::any_of(log.begin(), log.end(), [](const std::string& l) { return l.find("to the start by a narrow way") != std::string::npos; }));
  EXPECT_GE(s["explored_fraction"].get<double>(), 0.9);
  EXPECT_TRUE(u["returned_home"].get<bool>());
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  if (HasFailure()) printSummaryAndLog(mission);
}

TEST(SimMissionTest, WithoutStreamPairsOnlyThePlannedPairsGiveDepth) {
  // The paper's configuration: depth at the viewpoint pairs (and the take-off pair) only.
  AppConfig config = defaults();
  config.perception.stream_pair_spacing_m = 0.0;
  SimMission mission(config, test::roomScene(), pairDepth(60.0));
  mission.run();
  const auto& u = mission.summary()["uavs"][0];
  EXPECT_EQ(streamPairs(mission), 0);
  EXPECT_GE(u["pairs"].get<int>(), 1);
  EXPECT_LE(u["depth_images"].get<int>(), u["pairs"].get<int>() + 1 + u["look_around_pairs"].get<int>())
      << "the planned pairs, the take-off pair and the look-around's";
  if (HasFailure()) printSummaryAndLog(mission);
}

// The full pipeline for `seconds`: depth from the pairs' images, poses from the VIO. Without
// the pose-error margin: it is for the drift of long missions (measured in
// docs/benchmarks.md). With it the room's 70 s flight on planned pairs alone took other viewpoints, and one of its 4
// pairs gives stray depth (ACC 0.58): 4 images are too few to score a margin by.
struct FullPipeline {
  MissionOptions options;
  AppConfig config = defaults();
  explicit FullPipeline(double seconds) : options(pairDepth(seconds)) {
    options.odometry = mission::OdometrySource::kVio;
    config.perception.pose_error_margin_m = 0.0;
  }
};

TEST(SimMissionTest, TheFullPipelineExploresTheRoomOnEstimatedDepthAndPoses) {
  // What the real drone gives and nothing else: depth from the pairs' images triangulated with
  // the VIO's poses, the VIO from the stream and the readings; planner, controller and map on
  // the estimates. Cut at 80 s, of which the look-around after take-off takes 25 s: most of
  // the room (a test, not an experiment).
  const FullPipeline run(80.0);
  SimMission mission(run.config, test::roomScene(), run.options);
  mission.run();
  const auto& s = mission.summary();
  const auto& odo = s["uavs"][0]["odometry"];
  std::printf("room, full pipeline, 80 s: explored %.1f %%, ATE %.3f m, AHD %.3f m, ACC@0.2 %.3f, COV@0.2 %.3f, VIO %.1f ms/frame\n",
              100.0 * s["explored_fraction"].get<double>(), odo["ate_m"].get<double>(), s["map"]["ahd_m"].get<double>(),
              s["map"]["acc"].get<double>(), s["map"]["cov"].get<double>(), odo["vio"]["ms_per_frame"].get<double>());
  ASSERT_TRUE(odo.contains("vio"));
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_GE(streamPairs(mission), 8) << "frames of the stream 0.5 m apart";
  EXPECT_EQ(s["uavs"][0]["look_arounds"].get<int>(), 1);
  // Measured with the look-around (2026-12-19): 89.2 % explored, ATE 0.099 m, AHD 0.205 m,
  // ACC 0.729 / COV 0.637 at 0.2 m (0.512 / 0.485 at 0.1 m), aligned ACC 0.851 after a 0.08 m
  // move. Before it (55 s, no scan): 60.6 % explored, ATE 0.043 m, ACC 0.735 at 0.1 m. Single
  // flights are chaotic: the thresholds leave room; the map's accuracy is judged on identical
  // flights (docs/benchmarks.md, "What spoils a stream pair's depth") and over the sweep.
  EXPECT_GE(s["explored_fraction"].get<double>(), 0.7);
  EXPECT_LT(odo["ate_m"].get<double>(), 0.15);
  EXPECT_GT(odo["vio"]["keyframes"].get<int>(), 10);
  EXPECT_LT(s["map"]["ahd_m"].get<double>(), 0.35);
  EXPECT_GT(s["map"]["cov"].get<double>(), 0.5);
  EXPECT_GT(s["map"]["acc"].get<double>(), 0.6);
  // The map carried by the ATE's alignment into the true frame: a small move, and what is left
  // after it is the pairs' own error.
  ASSERT_TRUE(s.contains("map_aligned"));
  std::printf("  aligned to the truth by the ATE's transform: AHD %.3f m, ACC@0.2 %.3f, COV@0.2 %.3f\n",
              s["map_aligned"]["ahd_m"].get<double>(), s["map_aligned"]["acc"].get<double>(), s["map_aligned"]["cov"].get<double>());
  EXPECT_LT(s["map_aligned"]["alignment"]["translation_m"].get<double>(), 0.2);
  EXPECT_GT(s["map_aligned"]["acc"].get<double>(), 0.75);
  if (HasFailure()) printSummaryAndLog(mission);
}

TEST(SimMissionTest, ALoopClosureOfTheVioRebuildsTheMapAndTheFlightGoesOn) {
  // The full pipeline in the room, its velocity readings 0.03 m/s off (a drift of a metre in
  // 35 s of blind turning), and places counted as "seen long ago" after 10 s instead of 30 s:
  // the drone looks back at the room's walls and closes a loop at 51 s.
  FullPipeline run(60.0);
  run.config.perception.stream_pair_spacing_m = 0.0;  // the flight the numbers below were measured on
  run.config.perception.pair_depth.baseline.enabled = false;  // ... which had no direction refinement
  run.config.perception.vio.loop_closure.enabled = true;
  run.config.perception.vio.loop_closure.min_age_s = 10.0;
  run.config.sim.sensors.velocity_bias_y_mps = 0.03;
  SimMission mission(run.config, test::roomScene(), run.options);
  mission.run();
  const auto& s = mission.summary();
  const auto& u = s["uavs"][0];
  std::printf("room, full pipeline, readings 0.03 m/s off: %d closures (largest %.3f m), %d rebuilds in %.0f ms, ATE %.3f m, "
              "ACC %.3f, AHD %.3f m\n",
              u["loop_closures"].get<int>(), u["odometry"]["vio"]["max_loop_shift_m"].get<double>(), u["map_rebuilds"].get<int>(),
              u["rebuild_ms"].get<double>(), u["odometry"]["ate_m"].get<double>(), s["map"]["at"]["tau_0.10"]["acc"].get<double>(),
              s["map"]["ahd_m"].get<double>());
  ASSERT_GE(u["loop_closures"].get<int>(), 1);
  EXPECT_EQ(u["map_rebuilds"].get<int>(), u["loop_closures"].get<int>()) << "each closure rebuilds the map";
  EXPECT_EQ(u["odometry"]["vio"]["loop_closures"].get<int>(), u["loop_closures"].get<int>());
  const auto& log = mission.agent().record().log;
  EXPECT_TRUE(std::any_of(log.begin(), log.end(), [](const std::string& l) { return l.find("map rebuilt") != std::string::npos; }));
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  // The same flight without loop closure (perception.vio.loop_closure.enabled = false; two
  // missions are too long for one test): ATE 0.151 m, AHD 0.487 m, ACC 0.419. With it: ATE
  // 0.127 m, AHD 0.475 m (surfaces mapped during the drift join the corrected frame), ACC 0.415
  // (the loop's frame is the one the recognised landmarks were mapped in, itself off the truth).
  // Measured on the renderer with ray packets (86de7f8); before it, 0.153 / 0.493 m without and
  // 0.132 / 0.444 m with.
  EXPECT_LT(u["odometry"]["ate_m"].get<double>(), 0.14);
  EXPECT_LT(s["map"]["ahd_m"].get<double>(), 0.482);
  if (HasFailure()) printSummaryAndLog(mission);
}

// The room flown for `options.max_sim_time_s` with `config`.
std::unique_ptr<SimMission> flyRoom(const AppConfig& config, const MissionOptions& options) {
  auto mission = std::make_unique<SimMission>(config, test::roomScene(), options);
  mission->run();
  return mission;
}

// Two missions sent the drone the same commands, to the last one.
void expectTheSameFlight(const SimMission& a, const SimMission& b) {
  const auto& x = a.agent().record().commanded;
  const auto& y = b.agent().record().commanded;
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i) ASSERT_EQ(x[i].position, y[i].position) << "command " << i;
}

TEST(SimMissionTest, AVioInTheShadowIsScoredWithoutChangingTheFlight) {
  // `--odometry shadow`: the oracle flies, the VIO gets the same stream and readings. Its
  // estimates must not reach the planner or the controller (the flight is the oracle's, to the
  // command), and the summary scores it against the truth.
  MissionOptions options;
  options.max_sim_time_s = 30.0;
  const auto oracle = flyRoom(defaults(), options);
  options.odometry = mission::OdometrySource::kShadow;
  const auto shadow = flyRoom(defaults(), options);
  expectTheSameFlight(*oracle, *shadow);
  const auto& odo = shadow->summary()["uavs"][0]["odometry"];
  ASSERT_TRUE(odo.contains("shadow_vio"));
  std::printf("shadow VIO, room, 30 s: ATE %.3f m (unaligned %.3f), %d frames\n", odo["shadow_vio"]["ate_m"].get<double>(),
              odo["shadow_vio"]["ate_unaligned_m"].get<double>(), odo["vio"]["frames"].get<int>());
  EXPECT_LT(odo["ate_m"].get<double>(), 0.02) << "the flight's odometry is the oracle";
  EXPECT_GT(odo["shadow_vio"]["ate_m"].get<double>(), odo["ate_m"].get<double>());
  EXPECT_LT(odo["shadow_vio"]["ate_m"].get<double>(), 0.15);
  EXPECT_GT(odo["vio"]["frames"].get<int>(), 300);
}

TEST(SimMissionTest, PairDepthInTheShadowIsScoredWithoutChangingTheFlight) {
  // `--depth shadow`: the oracle's depth flies; every request also goes, with the estimated
  // poses, to the pair estimator, whose depth builds a second map that is scored. The flight
  // and its map must be the oracle's, to the command and the voxel.
  MissionOptions options;
  options.max_sim_time_s = 40.0;
  const auto oracle = flyRoom(defaults(), options);
  options.depth = mission::DepthSource::kShadow;
  const auto shadow = flyRoom(defaults(), options);
  expectTheSameFlight(*oracle, *shadow);
  EXPECT_EQ(oracle->map().map().occupiedCenters(), shadow->map().map().occupiedCenters());
  const auto& s = shadow->summary();
  EXPECT_FALSE(oracle->summary().contains("map_shadow"));
  ASSERT_TRUE(s.contains("map_shadow"));
  const auto& m = s["map_shadow"];
  std::printf("shadow pair depth, room, 40 s: %d images, ACC %.3f, COV %.3f, AHD %.3f m (flight's map ACC %.3f, COV %.3f)\n",
              m["depth_images"].get<int>(), m["acc"].get<double>(), m["cov"].get<double>(), m["ahd_m"].get<double>(),
              s["map"]["at"]["tau_0.10"]["acc"].get<double>(), s["map"]["at"]["tau_0.10"]["cov"].get<double>());
  EXPECT_EQ(m["depth_images"].get<int>(), s["uavs"][0]["depth_images"].get<int>()) << "every request has its shadow";
  EXPECT_GT(m["occupied_voxels"].get<int>(), 500);
  EXPECT_GT(m["at"]["tau_0.10"]["acc"].get<double>(), 0.9) << "oracle poses: the pairs' depth lies on the walls";
  EXPECT_GT(m["pair_geometry_error"]["pairs"].get<int>(), 0);
  EXPECT_LT(m["pair_geometry_error"]["baseline_length_percent"]["p95"].get<double>(), 1e-6) << "oracle poses are the truth";
}

TEST(SimMissionTest, TheShadowDepthSeparatesThePairsGeometryFromTheInsertionPose) {
  // Odometry 5 cm off per frame, independently: a pair's relative pose is off by ~7 cm, which
  // bends its depth, and its reference pose moves the image. The truth for either takes that
  // error away: the map gets better with each, best with both.
  AppConfig config = defaults();
  config.oracle.odometry.position_noise_m = 0.05;
  MissionOptions options;
  options.max_sim_time_s = 40.0;
  options.depth = mission::DepthSource::kShadow;
  auto shadowMap = [&](ShadowPoses geometry, ShadowPoses insertion) {
    config.evaluation.shadow_depth.pair_geometry = geometry;
    config.evaluation.shadow_depth.insertion = insertion;
    return flyRoom(config, options)->summary()["map_shadow"];
  };
  const nlohmann::json estimated_map = shadowMap(ShadowPoses::kEstimated, ShadowPoses::kEstimated);
  const nlohmann::json true_geometry_map = shadowMap(ShadowPoses::kTruth, ShadowPoses::kEstimated);
  // At τ = 0.1 m, where the thresholds below were measured (the headline 0.2 m is lenient
  // enough that 5 cm of noise hardly shows).
  const double estimated = estimated_map["at"]["tau_0.10"]["acc"].get<double>();
  const double true_geometry = true_geometry_map["at"]["tau_0.10"]["acc"].get<double>();
  const double truth = shadowMap(ShadowPoses::kTruth, ShadowPoses::kTruth)["at"]["tau_0.10"]["acc"].get<double>();
  // The pairs' relative pose as triangulated: ~7 cm off on baselines of about a metre.
  EXPECT_GT(estimated_map["pair_geometry_error"]["baseline_length_percent"]["p95"].get<double>(), 1.0);
  EXPECT_LT(true_geometry_map["pair_geometry_error"]["baseline_length_percent"]["p95"].get<double>(), 1e-6);
  std::printf("shadow ACC with 5 cm odometry noise: estimated %.3f, true pair geometry %.3f, truth %.3f\n", estimated,
              true_geometry, truth);
  EXPECT_GT(true_geometry, estimated + 0.05);
  EXPECT_GT(truth, true_geometry + 0.05);
  EXPECT_GT(truth, 0.9);
}

TEST(SimMissionTest, ThePaperNoneAblationTriangulatesConsecutiveFramesHalfAMetreApart) {
  // `--pair-eval none`: single viewpoints, and depth from consecutive frames every 0.5 m of
  // flight, estimated from their images like any pair.
  AppConfig config = defaults();
  config.exploration.pairs.evaluation = exploration::PairEvaluation::kNone;
  config.agent.periodic_pair_spacing_m = 0.5;
  SimMission mission(config, test::roomScene(), pairDepth(40.0));
  mission.run();
  const auto& s = mission.summary();
  const auto& u = s["uavs"][0];
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_GE(streamPairs(mission), 3) << "pairs every 0.5 m of flight";
  EXPECT_GT(u["depth_images"].get<int>(), u["pairs"].get<int>()) << "the periodic pairs give depth too";
  EXPECT_GT(s["explored_fraction"].get<double>(), 0.1);
  if (HasFailure()) printSummaryAndLog(mission);
}

TEST(SimMissionTest, TheSameSeedGivesTheSameMission) {
  MissionOptions options;
  options.max_sim_time_s = 60.0;
  auto once = [&] {
    SimMission mission(defaults(), test::roomScene(), options);
    mission.run();
    nlohmann::json s = mission.summary();
    s.erase("wall_time_s");
    s.erase("realtime_factor");
    s.erase("planning_ms");  // wall-clock timings
    return std::make_pair(s.dump(), mission.agent().record().commanded.size());
  };
  const auto a = once();
  const auto b = once();
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
}

// A search clearance the room has no space for fails every plan: the missions then show how
// often a drone that found no reachable target searches again.
TEST(SimMissionTest, ADroneAtRestDoesNotSearchAFailedProblemAgain) {
  MissionOptions options;
  options.max_sim_time_s = 40.0;
  auto failedSteps = [&](double retry_min_move_m) {
    AppConfig config = defaults();
    config.agent.planner.trajectory.astar.clearance_m = 1.3;  // no room in the room
    config.agent.retry_min_move_m = retry_min_move_m;
    SimMission mission(config, test::roomScene(), options);
    mission.run();
    int failed = 0;
    for (const auto& step : mission.agent().record().planning) failed += step.outcome == planning::PlanningOutcome::kNoReachableTarget;
    EXPECT_EQ(mission.summary()["collisions"].get<int>(), 0);
    return failed;
  };
  const int retrying = failedSteps(0.0);  // 0: every failed target gets its three attempts
  const int giving_up = failedSteps(mission::AgentParams{}.retry_min_move_m);
  std::printf("failed planning steps: %d retrying, %d giving up\n", retrying, giving_up);
  ASSERT_GT(retrying, 0) << "the clearance should make every plan fail";
  EXPECT_GT(giving_up, 0);
  EXPECT_LE(3 * giving_up, retrying + 2) << "each failed target searched once instead of three times";
}

// A whole fleet mission on the room with the given coordination.
std::unique_ptr<SimMission> roomFleetMission(mission::FleetScheme fleet) {
  MissionOptions options;
  options.uavs = 3;
  options.fleet = fleet;
  options.max_sim_time_s = 600.0;
  auto mission = std::make_unique<SimMission>(defaults(), test::roomScene(), options);
  mission->run();
  return mission;
}

// What every fleet mission must show; on failure the summary and the log are printed.
void expectSafeCompleteFleet(SimMission& mission) {
  const auto& s = mission.summary();
  EXPECT_TRUE(s["completed"].get<bool>());
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_GE(s["min_separation_m"].get<double>(), 1.0);
  EXPECT_GE(s["explored_fraction"].get<double>(), 0.85);
  if (::testing::Test::HasFailure()) {
    std::printf("%s\n", s.dump(2).c_str());
    const auto snapshot = mission.snapshot();  // kept alive while its log is read
    for (const auto& line : snapshot->log) std::printf("%s\n", line.c_str());
  }
}

TEST(SimMissionTest, ThreeDronesExploreTheRoomKeepingTheirSeparation) {
  const auto mission = roomFleetMission(mission::FleetScheme::kBaseNode);
  expectSafeCompleteFleet(*mission);
  const auto& s = mission->summary();
  ASSERT_EQ(s["uavs"].size(), 3u);
  int working = 0;
  for (const auto& u : s["uavs"]) {
    EXPECT_TRUE(u["returned_home"].get<bool>()) << "uav " << u["id"];
    if (u["pairs"].get<int>() > 0) ++working;
  }
  EXPECT_GE(working, 2) << "the base node shares the work";
  EXPECT_GT(s["base_node"]["assignments"].get<int>(), 10);
}

TEST(SimMissionTest, TheDistributedBaselineExploresTheRoomOnItsOwnMaps) {
  const auto mission = roomFleetMission(mission::FleetScheme::kRacer);
  expectSafeCompleteFleet(*mission);
  const auto& s = mission->summary();
  EXPECT_GT(s["racer"]["interactions"].get<int>(), 5);
  EXPECT_GT(s["racer"]["messages_sent"].get<int>(), 100);
  EXPECT_EQ(mission->baseNode(), nullptr);
}

TEST(SimMissionTest, TheOperatorsRegionGoesToItsDroneOnly) {
  MissionOptions options;
  options.uavs = 3;
  SimMission mission(defaults(), test::roomScene(), options);
  mission.advance(3.0);
  const planning::GroundRegion region{Eigen::Vector2d(3.0, 0.0), Eigen::Vector2d(6.0, 4.0)};
  mission.setRegion(2, region);
  int region_cells = 0, drone2_inside = 0;
  for (int step = 0; step < 60 && !mission.over(); ++step) {
    mission.advance(1.0);
    const auto snap = mission.snapshot();
    for (const auto& cell : snap->hgrid_cells) {
      const Vec3 c = 0.5 * (cell.min + cell.max);
      if (!region.contains(c)) continue;
      region_cells += cell.drone == 2 ? 1 : 0;  // -1 once drone 2 is on its way home
      EXPECT_TRUE(cell.drone == 2 || cell.drone == -1) << "cell at (" << c.x() << ", " << c.y() << ") went to drone "
                                                       << cell.drone << " at t = " << snap->sim_time_s;
    }
    // A frontier lies over the region when its best pair's midpoint does (as the planner decides).
    for (const auto& d : snap->drones) {
      const auto pair = std::find_if(snap->pairs.begin(), snap->pairs.end(), [&](const auto& p) { return p.frontier_id == d.target_frontier; });
      if (d.target_frontier < 0 || pair == snap->pairs.end()) continue;
      const bool inside = region.contains(pair->pair.midpoint());
      if (d.id == 2) {
        drone2_inside += inside ? 1 : 0;
      } else {
        EXPECT_FALSE(inside) << "drone " << d.id << " targets frontier " << d.target_frontier << " in the region at t = " << snap->sim_time_s;
      }
    }
  }
  EXPECT_GT(region_cells, 0);
  EXPECT_GT(drone2_inside, 0);
}

// Three drones on the room that hand a drone's cells over after 3 s, 6 s into the mission.
std::unique_ptr<SimMission> handoverMission() {
  AppConfig config = defaults();
  config.fleet.handover_after_s = 3.0;
  MissionOptions options;
  options.uavs = 3;
  auto mission = std::make_unique<SimMission>(config, test::roomScene(), options);
  mission->advance(6.0);
  return mission;
}

// The hgrid cells the base node has given drone `uav`.
long cellsOwnedBy(const SimMission& mission, int uav) {
  const auto snap = mission.snapshot();
  return std::count_if(snap->hgrid_cells.begin(), snap->hgrid_cells.end(), [&](const auto& c) { return c.drone == uav; });
}

bool logged(const SimMission& mission, const std::string& text) {
  const auto log = mission.snapshot()->log;
  return std::any_of(log.begin(), log.end(), [&](const std::string& l) { return l.find(text) != std::string::npos; });
}

TEST(SimMissionTest, APausedDroneHandsItsCellsOverAndGetsThemBack) {
  const auto handover = handoverMission();
  SimMission& mission = *handover;
  auto owned = [&](int uav) { return cellsOwnedBy(mission, uav); };
  mission.setPaused(1, true);
  mission.advance(1.0);
  EXPECT_GT(owned(1), 0) << "a short pause keeps the cells";
  mission.advance(3.0);
  EXPECT_EQ(owned(1), 0) << "after handover_after_s the others have them";
  const auto paused = mission.snapshot();
  EXPECT_LT(paused->drones[1].velocity_W.norm(), 0.1) << "a paused drone hovers";
  EXPECT_GT(owned(0) + owned(2), 0);
  mission.setPaused(1, false);
  mission.advance(2.0);
  EXPECT_GT(owned(1), 0) << "a resumed drone gets work again";
  EXPECT_TRUE(logged(mission, "its cells go to the others"));
}

TEST(SimMissionTest, ADroneThatLosesItsLinkStopsAndHandsItsCellsOver) {
  const auto handover = handoverMission();
  SimMission& mission = *handover;
  auto owned = [&](int uav) { return cellsOwnedBy(mission, uav); };
  ASSERT_GT(owned(1), 0);
  mission.setLinkOutage(1, true);
  mission.advance(2.0);
  EXPECT_GT(owned(1), 0) << "a short outage keeps the cells";
  EXPECT_TRUE(mission.agent(1).status().link_lost);
  // Commands stop arriving: the drone brakes on its command timeout (0.5 s) and hovers.
  EXPECT_LT(mission.snapshot()->drones[1].velocity_W.norm(), 0.1);
  mission.advance(2.5);  // 3 s after the last telemetry
  EXPECT_EQ(owned(1), 0) << "after handover_after_s of silence the others have them";
  EXPECT_GT(owned(0) + owned(2), 0);
  mission.setLinkOutage(1, false);
  mission.advance(2.0);
  EXPECT_FALSE(mission.agent(1).status().link_lost);
  EXPECT_GT(owned(1), 0) << "a drone whose link is back gets work again";
  EXPECT_TRUE(logged(mission, "silent for 3 s: its cells go to the others"));
  EXPECT_TRUE(logged(mission, "link lost"));
  EXPECT_TRUE(logged(mission, "link back"));
  EXPECT_THROW(mission.setLinkOutage(5, true), InputError);
}

TEST(SimMissionTest, MoreDronesThanStartPosesAreRefused) {
  MissionOptions options;
  options.uavs = 4;  // the room has three start poses
  EXPECT_THROW(SimMission(defaults(), test::roomScene(), options), InputError);
}

}  // namespace
}  // namespace parallax::app
