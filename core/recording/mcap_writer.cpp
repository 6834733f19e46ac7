#include "core/recording/mcap_writer.h"

#include <fcntl.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "core/common/errors.h"
#include "core/recording/internal/mcap_bytes.h"

namespace parallax::recording {

using internal::appendRecord;
using internal::ByteWriter;
using internal::Opcode;

void McapWriterParams::visit(ParamVisitor& v) {
  visitEnum(v, "compression", compression, EnumNames<McapCompression>(kMcapCompressionNames));
  v.value("zstd_level", zstd_level, ParamRange::between(1, 19));
  v.value("chunk_max_age_s", chunk_max_age_s, ParamRange::between(0.01, 60.0));
  v.value("chunk_max_kib", chunk_max_kib, ParamRange::between(1, 1 << 20));
  v.value("sync_each_chunk", sync_each_chunk);
}

void McapWriterParams::validate() const {
}

McapWriter::McapWriter(std::filesystem::path path, McapWriterParams params, std::string profile, std::string library,
                       WallClockFn wall_clock)
    : path_(std::move(path)), params_(params), wall_clock_(std::move(wall_clock)) {
  validateParams(params_);
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw FileError(path_.string() + ": cannot create: " + std::strerror(errno));
  // Header (op 0x01): profile String, library String.
  std::string header;
  ByteWriter h(header);
  h.string(profile);
  h.string(library);
  std::string start(internal::kMcapMagic);
  appendRecord(start, Opcode::kHeader, header);
  writeToFile(start, true);
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): the owner calls close() to see errors
  }
  if (fd_ >= 0) ::close(fd_);
}

void McapWriter::checkOpen() const {
  if (closed_) throw FileError(path_.string() + ": the log is already closed");
  if (failed_) throw FileError(path_.string() + ": an earlier write failed; the log takes no more");
}

void McapWriter::fail(const std::string& what) {
  failed_ = true;
  throw FileError(path_.string() + ": " + what + ": " + std::strerror(errno));
}

void McapWriter::writeToFile(std::string_view bytes, bool in_data_section) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  if (in_data_section) data_crc_ = internal::crc32Update(data_crc_, bytes);
  file_offset_ += bytes.size();
}

std::pair<std::uint64_t, std::uint64_t> McapWriter::writeUnchunked(internal::Opcode opcode, std::string_view content) {
  std::string record;
  appendRecord(record, opcode, content);
  const std::uint64_t offset = file_offset_;
  writeToFile(record, true);
  return {offset, record.size()};
}

void McapWriter::syncFile() {
  if (params_.sync_each_chunk && ::fdatasync(fd_) != 0 && errno != EINVAL) fail("fdatasync failed");
}

McapSchemaId McapWriter::addSchema(std::string name, std::string encoding, std::string data) {
  checkOpen();
  if (schemas_.size() >= 0xFFFE) throw FileError(path_.string() + ": too many schemas");
  const McapSchemaId id{static_cast<std::uint16_t>(schemas_.size() + 1)};  // 0 means "no schema"
  // Schema (op 0x03): id uint16, name String, encoding String, data uint32-prefixed Bytes.
  std::string content;
  ByteWriter w(content);
  w.u16(id.value);
  w.string(name);
  w.string(encoding);
  w.bytes32(data);
  appendRecord(chunk_records_, Opcode::kSchema, content);
  schemas_.push_back({id, std::move(content)});
  return id;
}

McapChannelId McapWriter::addChannel(std::string topic, std::string message_encoding, McapSchemaId schema,
                                     std::map<std::string, std::string> metadata) {
  checkOpen();
  if (schema.value > schemas_.size()) throw FileError(path_.string() + ": channel " + topic + " names an unknown schema");
  if (channels_.size() >= 0xFFFF) throw FileError(path_.string() + ": too many channels");
  const McapChannelId id{static_cast<std::uint16_t>(channels_.size())};
  // Channel (op 0x04): id uint16, schema_id uint16, topic String, message_encoding String,
  // metadata Map<string, string>.
  std::string content;
  ByteWriter w(content);
  w.u16(id.value);
  w.u16(schema.value);
  w.string(topic);
  w.string(message_encoding);
  w.stringMap(metadata);
  appendRecord(chunk_records_, Opcode::kChannel, content);
  channels_.push_back({id, std::move(content)});
  return id;
}

void McapWriter::write(McapChannelId channel, std::uint64_t log_time_ns, std::string_view data,
                       std::optional<std::uint32_t> sequence) {
  checkOpen();
  if (channel.value >= channels_.size()) throw FileError(path_.string() + ": message on an unknown channel");
  ChannelRecord& record = channels_[channel.value];
  if (!chunk_has_messages_) {
    chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
    chunk_has_messages_ = true;
    chunk_opened_ = wall_clock_();
  }
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  message_start_ns_ = message_count_ == 0 ? log_time_ns : std::min(message_start_ns_, log_time_ns);
  message_end_ns_ = message_count_ == 0 ? log_time_ns : std::max(message_end_ns_, log_time_ns);
  chunk_index_[channel.value].emplace_back(log_time_ns, chunk_records_.size());
  // Message (op 0x05): channel_id uint16, sequence uint32, log_time, publish_time, data Bytes.
  ByteWriter w(chunk_records_);
  w.u8(static_cast<std::uint8_t>(Opcode::kMessage));
  w.u64(2 + 4 + 8 + 8 + data.size());
  w.u16(channel.value);
  w.u32(sequence ? *sequence : record.next_sequence);
  ++record.next_sequence;
  w.u64(log_time_ns);
  w.u64(log_time_ns);
  w.raw(data);
  ++record.message_count;
  ++message_count_;
  if (chunk_records_.size() >= static_cast<std::size_t>(params_.chunk_max_kib) * 1024) {
    flush();
  } else {
    flushIfDue();
  }
}

void McapWriter::attach(std::string name, std::string media_type, std::uint64_t log_time_ns, std::string_view data) {
  checkOpen();
  // Attachment (op 0x09): log_time, create_time, name String, media_type String,
  // data uint64-prefixed Bytes, crc uint32 of the preceding fields. Never inside a chunk.
  std::string content;
  ByteWriter w(content);
  w.u64(log_time_ns);
  w.u64(0);  // create time unknown
  w.string(name);
  w.string(media_type);
  w.bytes64(data);
  w.u32(internal::crc32Update(0, content));
  const auto [offset, length] = writeUnchunked(Opcode::kAttachment, content);
  // Attachment Index (op 0x0A): offset, length, log_time, create_time, data_size, name, media_type.
  std::string index;
  ByteWriter i(index);
  i.u64(offset);
  i.u64(length);
  i.u64(log_time_ns);
  i.u64(0);
  i.u64(data.size());
  i.string(name);
  i.string(media_type);
  attachment_indexes_.push_back({std::move(index)});
}

void McapWriter::addMetadata(std::string name, std::map<std::string, std::string> entries) {
  checkOpen();
  // Metadata (op 0x0C): name String, metadata Map<string, string>. Never inside a chunk.
  std::string content;
  ByteWriter w(content);
  w.string(name);
  w.stringMap(entries);
  const auto [offset, length] = writeUnchunked(Opcode::kMetadata, content);
  // Metadata Index (op 0x0D): offset, length, name.
  std::string index;
  ByteWriter i(index);
  i.u64(offset);
  i.u64(length);
  i.string(name);
  metadata_indexes_.push_back({std::move(index)});
}

bool McapWriter::flushIfDue() {
  if (closed_ || failed_ || chunk_records_.empty() || !chunk_has_messages_) return false;
  const std::chrono::duration<double> age = wall_clock_() - chunk_opened_;
  if (age.count() < params_.chunk_max_age_s) return false;
  flush();
  return true;
}

void McapWriter::flush() {
  checkOpen();
  if (chunk_records_.empty()) return;
  writeChunk();
  syncFile();
}

void McapWriter::writeChunk() {
  std::string compressed;
  std::string_view stored = chunk_records_;
  std::string compression_name;
  if (params_.compression == McapCompression::kZstd) {
    compressed.resize(ZSTD_compressBound(chunk_records_.size()));
    const std::size_t n = ZSTD_compress(compressed.data(), compressed.size(), chunk_records_.data(),
                                        chunk_records_.size(), params_.zstd_level);
    if (ZSTD_isError(n)) throw FileError(path_.string() + ": zstd: " + ZSTD_getErrorName(n));
    compressed.resize(n);
    stored = compressed;
    compression_name = "zstd";
  }
  const std::uint64_t start_ns = chunk_has_messages_ ? chunk_start_ns_ : 0;
  const std::uint64_t end_ns = chunk_has_messages_ ? chunk_end_ns_ : 0;
  // Chunk (op 0x06): message_start_time, message_end_time, uncompressed_size,
  // uncompressed_crc uint32, compression String, records uint64-prefixed Bytes.
  std::string content;
  ByteWriter c(content);
  c.u64(start_ns);
  c.u64(end_ns);
  c.u64(chunk_records_.size());
  c.u32(internal::crc32Update(0, chunk_records_));
  c.string(compression_name);
  c.bytes64(stored);
  std::string out;
  appendRecord(out, Opcode::kChunk, content);
  const std::uint64_t chunk_offset = file_offset_;
  const std::uint64_t chunk_length = out.size();
  // Message Index (op 0x07) per channel of the chunk: channel_id uint16,
  // records Array<Tuple<Timestamp, uint64>> (offsets into the uncompressed records).
  std::map<std::uint16_t, std::uint64_t> index_offsets;
  for (const auto& [channel, entries] : chunk_index_) {
    std::string index;
    ByteWriter m(index);
    m.u16(channel);
    m.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time_ns, offset] : entries) {
      m.u64(time_ns);
      m.u64(offset);
    }
    index_offsets[channel] = chunk_offset + out.size();
    appendRecord(out, Opcode::kMessageIndex, index);
  }
  const std::uint64_t index_length = out.size() - chunk_length;
  writeToFile(out, true);

  // Chunk Index (op 0x08): message_start_time, message_end_time, chunk_start_offset,
  // chunk_length, message_index_offsets Map<uint16, uint64>, message_index_length,
  // compression String, compressed_size, uncompressed_size.
  std::string chunk_index;
  ByteWriter ci(chunk_index);
  ci.u64(start_ns);
  ci.u64(end_ns);
  ci.u64(chunk_offset);
  ci.u64(chunk_length);
  ci.u32(static_cast<std::uint32_t>(index_offsets.size() * 10));
  for (const auto& [channel, offset] : index_offsets) {
    ci.u16(channel);
    ci.u64(offset);
  }
  ci.u64(index_length);
  ci.string(compression_name);
  ci.u64(stored.size());
  ci.u64(chunk_records_.size());
  chunk_indexes_.push_back(std::move(chunk_index));

  chunk_records_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

void McapWriter::close() {
  if (closed_ || failed_) return;
  flush();
  closed_ = true;
  // Data End (op 0x0F): data_section_crc uint32 over every byte before this record.
  std::string data_end_content;
  ByteWriter(data_end_content).u32(data_crc_);
  std::string data_end;
  appendRecord(data_end, Opcode::kDataEnd, data_end_content);
  writeToFile(data_end, false);

  // The summary, grouped by opcode, each group found again by a Summary Offset record.
  const std::uint64_t summary_start = file_offset_;
  std::string summary;
  std::string offsets;
  auto group = [&](Opcode opcode, const auto& contents, auto content_of) {
    if (contents.empty()) return;
    const std::uint64_t group_start = summary_start + summary.size();
    for (const auto& item : contents) appendRecord(summary, opcode, content_of(item));
    // Summary Offset (op 0x0E): group_opcode uint8, group_start, group_length.
    std::string content;
    ByteWriter o(content);
    o.u8(static_cast<std::uint8_t>(opcode));
    o.u64(group_start);
    o.u64(summary_start + summary.size() - group_start);
    appendRecord(offsets, Opcode::kSummaryOffset, content);
  };
  group(Opcode::kSchema, schemas_, [](const SchemaRecord& s) -> std::string_view { return s.content; });
  group(Opcode::kChannel, channels_, [](const ChannelRecord& c) -> std::string_view { return c.content; });
  group(Opcode::kChunkIndex, chunk_indexes_, [](const std::string& c) -> std::string_view { return c; });
  group(Opcode::kAttachmentIndex, attachment_indexes_,
        [](const IndexedRecord& a) -> std::string_view { return a.index_content; });
  group(Opcode::kMetadataIndex, metadata_indexes_,
        [](const IndexedRecord& m) -> std::string_view { return m.index_content; });
  // Statistics (op 0x0B): message_count, schema_count uint16, channel_count uint32,
  // attachment_count uint32, metadata_count uint32, chunk_count uint32, message_start_time,
  // message_end_time, channel_message_counts Map<uint16, uint64>.
  std::string stats;
  ByteWriter s(stats);
  s.u64(message_count_);
  s.u16(static_cast<std::uint16_t>(schemas_.size()));
  s.u32(static_cast<std::uint32_t>(channels_.size()));
  s.u32(static_cast<std::uint32_t>(attachment_indexes_.size()));
  s.u32(static_cast<std::uint32_t>(metadata_indexes_.size()));
  s.u32(static_cast<std::uint32_t>(chunk_indexes_.size()));
  s.u64(message_start_ns_);
  s.u64(message_end_ns_);
  s.u32(static_cast<std::uint32_t>(channels_.size() * 10));
  for (const ChannelRecord& c : channels_) {
    s.u16(c.id.value);
    s.u64(c.message_count);
  }
  const std::vector<std::string> statistics{stats};
  group(Opcode::kStatistics, statistics, [](const std::string& c) -> std::string_view { return c; });

  const std::uint64_t summary_offset_start = summary_start + summary.size();
  // Footer (op 0x02): summary_start, summary_offset_start, summary_crc uint32 over every byte
  // from the summary's start through summary_offset_start.
  std::string tail = summary + offsets;
  std::string footer_prefix;
  ByteWriter f(footer_prefix);
  f.u8(static_cast<std::uint8_t>(Opcode::kFooter));
  f.u64(8 + 8 + 4);
  f.u64(summary_start);
  f.u64(offsets.empty() ? 0 : summary_offset_start);
  const std::uint32_t summary_crc = internal::crc32Update(internal::crc32Update(0, tail), footer_prefix);
  tail += footer_prefix;
  ByteWriter(tail).u32(summary_crc);
  tail.append(internal::kMcapMagic);
  writeToFile(tail, false);
  if (::fsync(fd_) != 0 && errno != EINVAL) fail("fsync failed");
  if (::close(fd_) != 0) {
    fd_ = -1;
    fail("close failed");
  }
  fd_ = -1;
}

}  // namespace parallax::recording
