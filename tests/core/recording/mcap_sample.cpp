// Writes a sample MCAP log with every kind of record our writer makes, for the independent
// reader's check (mcap_js/read_mcap.mjs). Usage: parallax_mcap_sample OUT.mcap MESSAGES
#include <cstdlib>
#include <iostream>
#include <string>

#include "core/common/errors.h"
#include "core/recording/mcap_writer.h"

int main(int argc, char** argv) {
  using namespace parallax::recording;
  if (argc != 3) {
    std::cerr << "usage: parallax_mcap_sample OUT.mcap MESSAGES\n";
    return 2;
  }
  const int messages = std::atoi(argv[2]);
  try {
    McapWriterParams params;
    params.chunk_max_kib = 4;  // several chunks
    McapWriter writer(argv[1], params, "x-parallax", "parallax_mcap_sample");
    const McapSchemaId log_schema = writer.addSchema(
        "foxglove.Log", "jsonschema",
        R"({"type":"object","properties":{"timestamp":{"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}},"level":{"type":"integer"},"message":{"type":"string"},"name":{"type":"string"},"file":{"type":"string"},"line":{"type":"integer"}}})");
    const McapChannelId log = writer.addChannel("/log", "json", log_schema);
    const McapChannelId raw = writer.addChannel("/raw", "x-parallax-bytes", McapSchemaId{}, {{"note", "no schema"}});
    writer.addMetadata("mission", {{"scene", "industrial"}, {"seed", "1"}});
    writer.attach("config.yaml", "application/yaml", 0, "agent:\n  pair_count: 4\n");
    for (int i = 0; i < messages; ++i) {
      const std::uint64_t t = 50'000'000ULL * static_cast<std::uint64_t>(i);
      if (i % 4 == 3) {
        writer.write(raw, t, std::string(static_cast<std::size_t>(i % 97), static_cast<char>(i)));
      } else {
        const std::string json = R"({"timestamp":{"sec":)" + std::to_string(t / 1'000'000'000ULL) + R"(,"nsec":)" +
                                 std::to_string(t % 1'000'000'000ULL) + R"(},"level":2,"message":"step )" +
                                 std::to_string(i) + R"(","name":"agent","file":"","line":0})";
        writer.write(log, t, json);
      }
    }
    writer.close();
  } catch (const parallax::FileError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
