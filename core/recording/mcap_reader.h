#pragma once
// Reads an MCAP file from the front, record by record, as a log cut by a kill or a full disk
// must be read: everything up to the first incomplete or damaged record is delivered, and the
// report says where and why reading stopped. Chunk CRCs are checked. Used by the export and
// replay of a mission's log and by the writer's tests.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/recording/mcap_writer.h"

namespace parallax::recording {

struct McapSchemaInfo {
  McapSchemaId id;
  std::string name;
  std::string encoding;
  std::string data;
};

struct McapChannelInfo {
  McapChannelId id;
  McapSchemaId schema;
  std::string topic;
  std::string message_encoding;
  std::map<std::string, std::string> metadata;
};

struct McapMessage {
  const McapChannelInfo* channel = nullptr;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::string_view data;  // valid during the callback only
};

struct McapAttachment {
  std::string name;
  std::string media_type;
  std::uint64_t log_time_ns = 0;
  std::string data;
};

struct McapReadReport {
  bool complete = false;          // the data end, the footer and the trailing magic were found
  std::uint64_t messages = 0;
  std::uint64_t chunks = 0;
  std::uint64_t readable_bytes = 0;  // the file up to the last record read whole
  std::uint64_t file_bytes = 0;
  std::string stopped_because;    // empty when complete
};

class McapReader {
 public:
  /// Throws FileError when the file cannot be opened or does not start with MCAP's magic.
  explicit McapReader(std::filesystem::path path);

  /// Delivers every message in file order; schemas, channels, attachments and metadata are
  /// collected on the way. Never throws on a damaged file: the report says where it stopped.
  McapReadReport read(const std::function<void(const McapMessage&)>& on_message);

  const std::map<std::uint16_t, McapSchemaInfo>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, McapChannelInfo>& channels() const { return channels_; }
  const std::vector<McapAttachment>& attachments() const { return attachments_; }
  const std::vector<std::pair<std::string, std::map<std::string, std::string>>>& metadata() const { return metadata_; }
  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }

 private:
  // Parses the records of `bytes` (the file's data section or a chunk's records). Returns an
  // empty string, or why it stopped.
  std::string readRecords(std::string_view bytes, bool in_chunk, McapReadReport& report,
                          const std::function<void(const McapMessage&)>& on_message);

  std::filesystem::path path_;
  std::string profile_;
  std::string library_;
  std::map<std::uint16_t, McapSchemaInfo> schemas_;
  std::map<std::uint16_t, McapChannelInfo> channels_;
  std::vector<McapAttachment> attachments_;
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> metadata_;
};

}  // namespace parallax::recording
