// The mission's log kept up with a Mission that no simulator wraps (core/record/mission_recorder.h):
// what a relay mission will record. Two drones in the room; the log is read back.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <map>
#include <string>


#include "core/record/mission_recorder.h"
#include "core/mission/lockstep_executor.h"
#include "core/recording/mcap_reader.h"
#include "tests/support/room_fleet.h"

namespace parallax::record {
namespace {

class MissionRecorderTest : public ::testing::Test {
 protected:
  MissionRecorderTest() {
    executor_.add(sim_.world, test::kPhysicsStep);
    mission_.schedule(executor_);
    std::filesystem::create_directories(dir_);
  }
  ~MissionRecorderTest() override { std::filesystem::remove_all(dir_); }
  MissionRecorder recorder(const std::filesystem::path& path, RecordedTruth truth = {}) {
    auto log = std::make_unique<MissionLog>(path, params_, mission_.uavs(), std::map<std::string, std::string>{{"scene", "room"}},
                                            "recording: {}\n");
    return MissionRecorder(std::move(log), mission_, tap_, [this](bool with_map) { return mission_.snapshot(with_map); },
                           std::move(truth));
  }
  /// Flies `seconds`, recording at every step as a mission does.
  void fly(MissionRecorder& r, double seconds) {
    const TimePoint end = executor_.now() + fromSeconds(seconds);
    while (executor_.now() < end) {
      executor_.step();
      r.record(toSeconds(executor_.now()));
    }
  }
  /// Messages per topic in the file.
  static std::map<std::string, int> topics(const std::filesystem::path& path, recording::McapReadReport* report = nullptr) {
    recording::McapReader reader(path);
    std::map<std::string, int> count;
    const auto r = reader.read([&](const recording::McapMessage& m) { ++count[m.channel->topic]; });
    if (report) *report = r;
    return count;
  }

  test::TwoDronesInTheRoom sim_;
  mission::Mission mission_{sim_.clock, sim_.map, sim_.world.cameraIntrinsics(), sim_.drones(), mission::MissionSetup{}};
  mission::LockstepExecutor executor_{sim_.clock, test::kPhysicsStep};
  DepthTap tap_;
  MissionLogParams params_;
  std::filesystem::path dir_ = std::filesystem::temp_directory_path() /
                               ("parallax_recorder_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
};

TEST_F(MissionRecorderTest, RecordsAMissionWithoutASimulatorAroundIt) {
  MissionRecorder r = recorder(dir_ / "mission.mcap");
  fly(r, 20.0);
  r.recordFinal(toSeconds(executor_.now()));
  r.close({{"map.bt", "octomap bytes"}}, "{\"completed\": false}", toSeconds(executor_.now()));
  EXPECT_TRUE(r.recordingError().empty()) << r.recordingError();
  recording::McapReadReport report;
  const auto count = topics(dir_ / "mission.mcap", &report);
  EXPECT_TRUE(report.stopped_because.empty()) << report.stopped_because;
  for (const char* topic : {"/uav0/pose/estimate", "/uav1/pose/estimate", "/uav0/log", "/uav1/log", "/mission/scene",
                            "/map/occupied", "/uav0/telemetry"}) {
    EXPECT_GT(count.count(topic) ? count.at(topic) : 0, 0) << topic;
  }
  EXPECT_EQ(count.count("/uav0/pose/truth"), 0u) << "no truth without a simulator";
  // Estimates on the 25 Hz grid, over the time in the air (less than the 20 s flown).
  EXPECT_LE(count.at("/uav0/pose/estimate"), static_cast<int>(20.0 / params_.pose_period_s) + 1);
  EXPECT_GT(count.at("/uav0/pose/estimate"), static_cast<int>(5.0 / params_.pose_period_s));
  recording::McapReader reader(dir_ / "mission.mcap");
  reader.read([](const recording::McapMessage&) {});
  std::map<std::string, std::string> attached;
  for (const auto& a : reader.attachments()) attached[a.name] = a.data;
  EXPECT_EQ(attached["map.bt"], "octomap bytes");
  EXPECT_NE(attached["summary.json"].find("{\"completed\": false}"), std::string::npos);
}

TEST_F(MissionRecorderTest, TheOperatorsCommandsAreMessagesOfTheirOwn) {
  MissionRecorder r = recorder(dir_ / "mission.mcap");
  fly(r, 8.0);
  mission_.setPaused(1, true);
  fly(r, 1.0);
  mission_.setPaused(1, false);
  mission_.setRegion(0, planning::GroundRegion{Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(3, 4)});
  mission_.returnHome(1);
  fly(r, 1.0);
  r.close({}, "{}", toSeconds(executor_.now()));
  recording::McapReader reader(dir_ / "mission.mcap");
  std::vector<std::string> commands;
  std::vector<double> times;
  reader.read([&](const recording::McapMessage& m) {
    if (m.channel->topic != "/mission/operator") return;
    const std::string text(m.data);
    EXPECT_NE(text.find("\"uav\""), std::string::npos);
    const auto at = text.find("\"command\":\"");
    ASSERT_NE(at, std::string::npos) << text;
    commands.push_back(text.substr(at + 11, text.find('"', at + 11) - at - 11));
    if (commands.back() == "set_region") {
      EXPECT_NE(text.find("\"region_max\":[3.0,4.0]"), std::string::npos) << text;
    }
    times.push_back(double(m.log_time_ns) / 1e9);
  });
  EXPECT_EQ(commands, (std::vector<std::string>{"pause", "resume", "set_region", "return_home"}));
  ASSERT_EQ(times.size(), 4u);
  EXPECT_NEAR(times[0], 8.0, 0.01) << "stamped when the mission took it";
  bool described = false;
  for (const auto& [id, schema] : reader.schemas()) described = described || schema.name == "parallax.OperatorAction";
  EXPECT_TRUE(described);
}

TEST_F(MissionRecorderTest, TheSimulatorsTruthAndExtrasGoBesideTheMission) {
  RecordedTruth truth;
  truth.pose_count = [this](int uav) { return sim_.world.groundTruth(uav).size(); };
  truth.pose = [this](int uav, std::size_t i) {
    const auto& g = sim_.world.groundTruth(uav)[i];
    return std::pair{toSeconds(g.stamp), g.T_W_B};
  };
  int extras = 0;
  truth.extras = [&](MissionLog& log) { log.explored(double(++extras), 1.0, 0.5); };
  MissionRecorder r = recorder(dir_ / "mission.mcap", std::move(truth));
  fly(r, 4.0);
  r.close({}, "{}", toSeconds(executor_.now()));
  const auto count = topics(dir_ / "mission.mcap");
  EXPECT_GT(count.at("/uav1/pose/truth"), 50) << "the truth from the start, on the grid";
  EXPECT_EQ(count.at("/mission/explored"), extras);
  // One extra per record: a record at most every pose period, at the first step after it.
  EXPECT_LE(extras, static_cast<int>(4.0 / params_.pose_period_s) + 1);
  EXPECT_GE(extras, static_cast<int>(0.9 * 4.0 / params_.pose_period_s));
}

/// The file size limit set to `bytes` while it lives: a write beyond it fails (EFBIG) as a
/// write to a full disk does (ENOSPC); the signal it would raise is ignored meanwhile.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    previous_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limited = saved_;
    limited.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &limited);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_);
  }

 private:
  rlimit saved_{};
  void (*previous_)(int) = nullptr;
};

TEST_F(MissionRecorderTest, AFullDiskStopsTheLogAndTheMissionFliesOn) {
  const std::filesystem::path path = dir_ / "mission.mcap";
  params_.file.chunk_max_kib = 1;  // every record's messages fill a chunk, written at once
  MissionRecorder r = recorder(path);
  fly(r, 2.0);
  {
    const FileSizeLimit full(std::filesystem::file_size(path) + 512);
    fly(r, 10.0);
    EXPECT_FALSE(r.recordingError().empty());
    EXPECT_EQ(r.log(), nullptr) << "the log stopped";
  }
  const std::size_t estimates = mission_.agent(0).record().estimated.size();
  fly(r, 5.0);
  EXPECT_GT(mission_.agent(0).record().estimated.size(), estimates) << "the mission flies on unrecorded";
  r.close({{"map.bt", "x"}}, "{}", toSeconds(executor_.now()));  // nothing left to close, and no exception
}

}  // namespace
}  // namespace parallax::record
