#pragma once
// A crash-safe MCAP writer (https://mcap.dev/spec). A mission's record is written as it
// happens: messages collect in a chunk that is compressed, written with its message indexes
// and handed to the disk when it is a second old (wall clock) or large, so a kill -9 or a
// power cut loses at most that second. close() adds the summary (schemas, channels, chunk,
// attachment and metadata indexes, statistics, summary offsets) and the footer that indexed
// readers (Foxglove, `mcap` CLI, @mcap/core) start from; a file without them is still read
// from the front by McapReader and by streaming readers.
//
// Not thread-safe: one owner writes (the mission's recorder). Every write is checked; a
// failure (disk full, the folder removed) throws FileError naming the file, and the writer
// refuses further writes.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/params.h"

namespace parallax::recording {
namespace internal {
enum class Opcode : std::uint8_t;
}

enum class McapCompression { kNone, kZstd };
inline constexpr std::pair<std::string_view, McapCompression> kMcapCompressionNames[] = {
    {"none", McapCompression::kNone}, {"zstd", McapCompression::kZstd}};

struct McapWriterParams {
  McapCompression compression = McapCompression::kZstd;
  int zstd_level = 3;                // 1 (fast) .. 19; 3 keeps a mission's stream cheap on 2 cores
  double chunk_max_age_s = 1.0;      // wall time a message may wait in memory before it is on disk
  int chunk_max_kib = 1024;          // an uncompressed chunk this large is written at once
  bool sync_each_chunk = true;       // fdatasync after each chunk: the OS's cache survives no power cut
  void visit(ParamVisitor& v);
  void validate() const;
};

/// Ids are the file's own (non-zero for schemas, as the specification asks).
struct McapSchemaId {
  std::uint16_t value = 0;
};
struct McapChannelId {
  std::uint16_t value = 0;
};

/// Steady wall time, injectable so that tests step it instead of sleeping.
using WallClockFn = std::function<std::chrono::steady_clock::time_point()>;

class McapWriter {
 public:
  /// Creates (or truncates) `path` and writes the magic and the header. `profile` is the
  /// specification's header profile ("" or a custom "x-…"), `library` names the writer.
  McapWriter(std::filesystem::path path, McapWriterParams params, std::string profile, std::string library,
             WallClockFn wall_clock = [] { return std::chrono::steady_clock::now(); });
  /// Closes the file properly if close() was not called (errors are swallowed: a destructor
  /// cannot report them; call close() to see them).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// `encoding` is a well-known schema encoding ("jsonschema", "protobuf", …), `data` the schema.
  McapSchemaId addSchema(std::string name, std::string encoding, std::string data);
  /// `message_encoding` is a well-known message encoding ("json", "protobuf", …).
  McapChannelId addChannel(std::string topic, std::string message_encoding, McapSchemaId schema,
                           std::map<std::string, std::string> metadata = {});

  /// One message; log_time is the mission's clock in ns (the publish time is the same). The
  /// sequence is counted per channel unless the caller gives its own (a camera's frame number).
  void write(McapChannelId channel, std::uint64_t log_time_ns, std::string_view data,
             std::optional<std::uint32_t> sequence = std::nullopt);
  /// A file kept whole beside the messages (the resolved config, the scene).
  void attach(std::string name, std::string media_type, std::uint64_t log_time_ns, std::string_view data);
  void addMetadata(std::string name, std::map<std::string, std::string> entries);

  /// Writes the open chunk now if it is older than chunk_max_age_s; for a caller's timer, so
  /// that a quiet stream is on disk too. Returns whether it wrote.
  bool flushIfDue();
  /// Writes the open chunk and hands the file to the disk.
  void flush();
  /// flush(), then the data end, the summary, its offsets and the footer. Idempotent.
  void close();

  const std::filesystem::path& path() const { return path_; }
  std::uint64_t messageCount() const { return message_count_; }
  std::uint64_t bytesWritten() const { return file_offset_; }

 private:
  struct SchemaRecord {
    McapSchemaId id;
    std::string content;  // the serialised record content, duplicated in the summary
  };
  struct ChannelRecord {
    McapChannelId id;
    std::string content;
    std::uint32_t next_sequence = 0;
    std::uint64_t message_count = 0;
  };
  struct IndexedRecord {  // attachments and metadata: where each is, for the summary's index
    std::string index_content;
  };

  void writeChunk();
  void writeToFile(std::string_view bytes, bool in_data_section);
  /// A record of the data section outside any chunk (attachments, metadata): its offset and length.
  std::pair<std::uint64_t, std::uint64_t> writeUnchunked(internal::Opcode opcode, std::string_view content);
  void syncFile();
  void fail(const std::string& what);
  void checkOpen() const;

  std::filesystem::path path_;
  McapWriterParams params_;
  WallClockFn wall_clock_;
  int fd_ = -1;
  bool closed_ = false;
  bool failed_ = false;
  std::uint64_t file_offset_ = 0;
  std::uint32_t data_crc_ = 0;  // every byte from the leading magic up to the Data End record

  std::vector<SchemaRecord> schemas_;
  std::vector<ChannelRecord> channels_;

  // The open chunk.
  std::string chunk_records_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  // channel -> (log time, offset)
  std::uint64_t chunk_start_ns_ = 0;
  std::uint64_t chunk_end_ns_ = 0;
  bool chunk_has_messages_ = false;
  std::chrono::steady_clock::time_point chunk_opened_{};

  // For the summary.
  std::vector<std::string> chunk_indexes_;
  std::vector<IndexedRecord> attachment_indexes_;
  std::vector<IndexedRecord> metadata_indexes_;
  std::uint64_t message_count_ = 0;
  std::uint64_t message_start_ns_ = 0;
  std::uint64_t message_end_ns_ = 0;
};

}  // namespace parallax::recording
