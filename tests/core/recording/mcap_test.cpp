#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/common/errors.h"
#include "core/recording/mcap_reader.h"
#include "core/recording/mcap_writer.h"

namespace parallax::recording {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A wall clock the test moves by hand.
struct SteppedClock {
  Clock::time_point now{};
  WallClockFn fn() {
    return [this] { return now; };
  }
};

// Per process: CTest runs each test (and each compression) as its own process, in parallel.
fs::path tempFile(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("parallax_mcap_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

struct Received {
  std::string topic;
  std::uint64_t time_ns;
  std::uint32_t sequence;
  std::string data;
};

std::vector<Received> readAll(const fs::path& path, McapReadReport* report = nullptr) {
  McapReader reader(path);
  std::vector<Received> out;
  const McapReadReport r = reader.read([&](const McapMessage& m) {
    out.push_back({m.channel->topic, m.log_time_ns, m.sequence, std::string(m.data)});
  });
  if (report) *report = r;
  return out;
}

McapWriterParams smallChunks(McapCompression compression) {
  McapWriterParams p;
  p.compression = compression;
  p.chunk_max_kib = 1;  // a few messages per chunk, so that chunks and indexes are exercised
  p.sync_each_chunk = false;
  return p;
}

class McapWriterTest : public ::testing::TestWithParam<McapCompression> {};

TEST_P(McapWriterTest, EveryRecordReadsBackInOrder) {
  const fs::path path = tempFile("round_trip.mcap");
  SteppedClock clock;
  {
    McapWriter writer(path, smallChunks(GetParam()), "x-parallax", "parallax test", clock.fn());
    const McapSchemaId pose = writer.addSchema("foxglove.PoseInFrame", "jsonschema", R"({"type":"object"})");
    const McapChannelId estimate = writer.addChannel("/uav0/pose/estimate", "json", pose, {{"frame", "world"}});
    const McapChannelId truth = writer.addChannel("/uav0/pose/truth", "json", pose);
    writer.addMetadata("mission", {{"scene", "industrial"}, {"seed", "1"}});
    writer.attach("config.yaml", "application/yaml", 0, "agent:\n  x: 1\n");
    for (int i = 0; i < 200; ++i) {
      const std::string body = R"({"i":)" + std::to_string(i) + "}";
      writer.write(i % 3 == 0 ? truth : estimate, 1'000'000ULL * static_cast<std::uint64_t>(i), body);
    }
    writer.close();
    EXPECT_EQ(writer.messageCount(), 200U);
  }
  McapReadReport report;
  const std::vector<Received> got = readAll(path, &report);
  EXPECT_TRUE(report.complete) << report.stopped_because;
  EXPECT_EQ(report.readable_bytes, report.file_bytes);
  EXPECT_GT(report.chunks, 3U);
  ASSERT_EQ(got.size(), 200U);
  std::uint32_t truth_seq = 0;
  std::uint32_t estimate_seq = 0;
  for (int i = 0; i < 200; ++i) {
    const bool is_truth = i % 3 == 0;
    EXPECT_EQ(got[i].topic, is_truth ? "/uav0/pose/truth" : "/uav0/pose/estimate");
    EXPECT_EQ(got[i].time_ns, 1'000'000ULL * static_cast<std::uint64_t>(i));
    EXPECT_EQ(got[i].sequence, is_truth ? truth_seq++ : estimate_seq++);
    EXPECT_EQ(got[i].data, R"({"i":)" + std::to_string(i) + "}");
  }
  McapReader reader(path);
  reader.read(nullptr);
  EXPECT_EQ(reader.profile(), "x-parallax");
  ASSERT_EQ(reader.channels().size(), 2U);
  EXPECT_EQ(reader.channels().at(0).metadata.at("frame"), "world");
  ASSERT_EQ(reader.schemas().size(), 1U);
  EXPECT_EQ(reader.schemas().begin()->second.name, "foxglove.PoseInFrame");
  ASSERT_EQ(reader.attachments().size(), 1U);
  EXPECT_EQ(reader.attachments()[0].data, "agent:\n  x: 1\n");
  ASSERT_EQ(reader.metadata().size(), 1U);
  EXPECT_EQ(reader.metadata()[0].second.at("scene"), "industrial");
}

INSTANTIATE_TEST_SUITE_P(Compression, McapWriterTest,
                         ::testing::Values(McapCompression::kNone, McapCompression::kZstd));

TEST(McapWriterTest, AChunkASecondOldIsOnDiskBeforeTheNextMessage) {
  const fs::path path = tempFile("age.mcap");
  SteppedClock clock;
  McapWriterParams params;
  params.sync_each_chunk = false;
  McapWriter writer(path, params, "", "parallax test", clock.fn());
  const McapChannelId log = writer.addChannel("/log", "json", McapSchemaId{});
  writer.write(log, 1, "first");
  clock.now += std::chrono::milliseconds(400);
  writer.write(log, 2, "second");
  EXPECT_FALSE(writer.flushIfDue());
  EXPECT_EQ(readAll(path).size(), 0U) << "still in memory: younger than a second";
  clock.now += std::chrono::milliseconds(700);
  EXPECT_TRUE(writer.flushIfDue());
  EXPECT_EQ(readAll(path).size(), 2U);
  // The same through write() alone: the third message waits, the fourth a second later takes it out.
  writer.write(log, 3, "third");
  clock.now += std::chrono::milliseconds(1100);
  writer.write(log, 4, "fourth");
  EXPECT_EQ(readAll(path).size(), 4U);
}

TEST(McapWriterTest, ALogCutAnywhereReadsUpToItsLastWholeChunk) {
  const fs::path path = tempFile("whole.mcap");
  SteppedClock clock;
  {
    McapWriter writer(path, smallChunks(McapCompression::kZstd), "", "parallax test", clock.fn());
    const McapChannelId channel = writer.addChannel("/telemetry", "json", McapSchemaId{});
    writer.attach("scene.yaml", "application/yaml", 0, "scene: x\n");
    for (int i = 0; i < 120; ++i) writer.write(channel, static_cast<std::uint64_t>(i), std::string(40, 'a' + i % 26));
  }  // the destructor closes it
  const std::string bytes = readBytes(path);
  McapReadReport whole;
  ASSERT_EQ(readAll(path, &whole).size(), 120U);
  ASSERT_TRUE(whole.complete);

  const fs::path cut = tempFile("cut.mcap");
  std::size_t previous = 0;
  for (std::size_t length = 8; length < bytes.size(); length += 37) {
    {
      std::ofstream out(cut, std::ios::binary | std::ios::trunc);
      out.write(bytes.data(), static_cast<std::streamsize>(length));
    }
    McapReadReport report;
    const std::size_t n = readAll(cut, &report).size();
    EXPECT_FALSE(report.complete);
    EXPECT_FALSE(report.stopped_because.empty());
    EXPECT_LE(report.readable_bytes, length);
    EXPECT_GE(n, previous) << "a longer prefix never reads fewer messages";
    previous = n;
  }
  EXPECT_EQ(previous, 120U) << "a log cut in its summary still has every message";
}

TEST(McapWriterTest, AFlippedByteInAChunkStopsReadingThere) {
  const fs::path path = tempFile("flip.mcap");
  SteppedClock clock;
  McapWriterParams params = smallChunks(McapCompression::kNone);
  {
    McapWriter writer(path, params, "", "parallax test", clock.fn());
    const McapChannelId channel = writer.addChannel("/log", "json", McapSchemaId{});
    for (int i = 0; i < 100; ++i) writer.write(channel, static_cast<std::uint64_t>(i), std::string(50, 'x'));
  }
  std::string bytes = readBytes(path);
  const std::size_t middle = bytes.find(std::string(50, 'x'), bytes.size() / 2);
  ASSERT_NE(middle, std::string::npos);
  bytes[middle + 3] = 'y';
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  McapReadReport report;
  const std::size_t n = readAll(path, &report).size();
  EXPECT_FALSE(report.complete);
  EXPECT_NE(report.stopped_because.find("CRC"), std::string::npos) << report.stopped_because;
  EXPECT_GT(n, 0U);
  EXPECT_LT(n, 100U);
}

TEST(McapWriterTest, AFullDiskIsAnErrorNamingTheFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  try {
    McapWriter writer("/dev/full", McapWriterParams{}, "", "parallax test");
    FAIL() << "a log on a full disk opened without an error";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
}

// The disk fills during the mission: a file-size limit stands in for it (writes past it fail
// with EFBIG instead of ENOSPC, through the same path).
TEST(McapWriterTest, ADiskFillingDuringTheMissionStopsTheLogWithAnError) {
  const fs::path path = tempFile("filling.mcap");
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 16 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  McapWriterParams params;
  params.chunk_max_kib = 1;
  params.compression = McapCompression::kNone;
  params.sync_each_chunk = false;
  std::string error;
  int written = 0;
  {
    McapWriter writer(path, params, "", "parallax test");
    const McapChannelId channel = writer.addChannel("/log", "json", McapSchemaId{});
    try {
      for (; written < 1000; ++written) writer.write(channel, static_cast<std::uint64_t>(written), std::string(100, 'x'));
    } catch (const FileError& e) {
      error = e.what();
    }
    EXPECT_THROW(writer.write(channel, 2000, "more"), FileError) << "a failed log takes no more";
  }
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(error.find(path.string()), std::string::npos) << error;
  EXPECT_LT(written, 1000);
  McapReadReport report;
  const std::size_t n = readAll(path, &report).size();
  EXPECT_FALSE(report.complete);
  EXPECT_GT(n, 50U) << "what reached the disk before it filled is still readable";
}

TEST(McapReaderTest, AFileThatIsNotMcapIsRefused) {
  const fs::path path = tempFile("not.mcap");
  {
    std::ofstream out(path);
    out << "hello, this is text";
  }
  EXPECT_THROW(McapReader{path}, FileError);
  EXPECT_THROW(McapReader{tempFile("missing.mcap").string() + "/nope"}, FileError);
}

}  // namespace
}  // namespace parallax::recording
