#include "core/recording/mcap_reader.h"

#include <zstd.h>

#include <fstream>

#include "core/common/errors.h"
#include "core/recording/internal/mcap_bytes.h"

namespace parallax::recording {

using internal::ByteReader;
using internal::Opcode;

namespace {

std::string atByte(std::uint64_t offset) { return " at byte " + std::to_string(offset); }

}  // namespace

McapReader::McapReader(std::filesystem::path path) : path_(std::move(path)) {
  std::ifstream in(path_, std::ios::binary);
  if (!in) throw FileError(path_.string() + ": cannot open");
  std::string magic(internal::kMcapMagic.size(), '\0');
  in.read(magic.data(), static_cast<std::streamsize>(magic.size()));
  if (!in || magic != internal::kMcapMagic) throw FileError(path_.string() + ": not an MCAP file (no MCAP magic at its start)");
}

McapReadReport McapReader::read(const std::function<void(const McapMessage&)>& on_message) {
  McapReadReport report;
  std::ifstream in(path_, std::ios::binary);
  if (!in) {
    report.stopped_because = "cannot open";
    return report;
  }
  in.seekg(0, std::ios::end);
  report.file_bytes = static_cast<std::uint64_t>(in.tellg());
  std::uint64_t offset = internal::kMcapMagic.size();
  in.seekg(static_cast<std::streamoff>(offset));
  bool data_ended = false;
  std::string content;
  report.readable_bytes = offset;
  while (true) {
    char prefix[internal::kRecordPrefixBytes];
    in.read(prefix, sizeof prefix);
    if (!in) {
      report.stopped_because = "the file ends" + atByte(offset) + " without a footer (cut by a kill or a full disk?)";
      return report;
    }
    ByteReader p(std::string_view(prefix, sizeof prefix));
    const auto opcode = static_cast<Opcode>(p.u8());
    const std::uint64_t length = p.u64();
    if (length > report.file_bytes - offset - internal::kRecordPrefixBytes) {
      report.stopped_because = "a record" + atByte(offset) + " runs past the end of the file (cut by a kill or a full disk?)";
      return report;
    }
    content.resize(length);
    in.read(content.data(), static_cast<std::streamsize>(length));
    const std::uint64_t record_offset = offset;
    offset += internal::kRecordPrefixBytes + length;
    ByteReader r(content);
    if (opcode == Opcode::kHeader) {
      profile_ = r.string();
      library_ = r.string();
    } else if (opcode == Opcode::kFooter) {
      std::string magic(internal::kMcapMagic.size(), '\0');
      in.read(magic.data(), static_cast<std::streamsize>(magic.size()));
      report.complete = data_ended && in && magic == internal::kMcapMagic;
      if (!report.complete) report.stopped_because = "the footer" + atByte(record_offset) + " is not followed by MCAP's magic";
      report.readable_bytes = report.complete ? offset + magic.size() : offset;
      return report;
    } else if (opcode == Opcode::kDataEnd) {
      data_ended = true;
    } else if (opcode == Opcode::kChunk && !data_ended) {
      r.u64();  // message start time
      r.u64();  // message end time
      const std::uint64_t uncompressed_size = r.u64();
      const std::uint32_t crc = r.u32();
      const std::string compression(r.string());
      const std::string_view stored = r.bytes64();
      if (!r.ok()) {
        report.stopped_because = "a damaged chunk" + atByte(record_offset);
        return report;
      }
      std::string records;
      if (compression.empty()) {
        records = std::string(stored);
      } else if (compression == "zstd") {
        records.resize(uncompressed_size);
        const std::size_t n = ZSTD_decompress(records.data(), records.size(), stored.data(), stored.size());
        if (ZSTD_isError(n) || n != uncompressed_size) {
          report.stopped_because = "the chunk" + atByte(record_offset) + " does not decompress";
          return report;
        }
      } else {
        report.stopped_because = "the chunk" + atByte(record_offset) + " uses compression '" + compression + "', which this reader lacks";
        return report;
      }
      if (crc != 0 && internal::crc32Update(0, records) != crc) {
        report.stopped_because = "the chunk" + atByte(record_offset) + " fails its CRC";
        return report;
      }
      ++report.chunks;
      std::string why = readRecords(records, true, report, on_message);
      if (!why.empty()) {
        report.stopped_because = why + " in the chunk" + atByte(record_offset);
        return report;
      }
    } else if (!data_ended) {
      std::string single;
      internal::appendRecord(single, opcode, content);
      std::string why = readRecords(single, false, report, on_message);
      if (!why.empty()) {
        report.stopped_because = why + atByte(record_offset);
        return report;
      }
    }
    // Summary records (after the data end) repeat what was read; skipped.
    report.readable_bytes = offset;
  }
}

std::string McapReader::readRecords(std::string_view bytes, bool in_chunk, McapReadReport& report,
                                    const std::function<void(const McapMessage&)>& on_message) {
  ByteReader all(bytes);
  while (all.position() < bytes.size()) {
    const auto opcode = static_cast<Opcode>(all.u8());
    const std::uint64_t length = all.u64();
    const std::string_view content = all.take(length);
    if (!all.ok()) return "a record runs past its end";
    ByteReader r(content);
    switch (opcode) {
      case Opcode::kSchema: {
        McapSchemaInfo s;
        s.id.value = r.u16();
        s.name = r.string();
        s.encoding = r.string();
        s.data = r.string();
        if (!r.ok()) return "a damaged schema";
        schemas_[s.id.value] = std::move(s);
        break;
      }
      case Opcode::kChannel: {
        McapChannelInfo c;
        c.id.value = r.u16();
        c.schema.value = r.u16();
        c.topic = r.string();
        c.message_encoding = r.string();
        c.metadata = r.stringMap();
        if (!r.ok()) return "a damaged channel";
        if (c.schema.value != 0 && !schemas_.contains(c.schema.value)) return "a channel naming an unknown schema";
        channels_[c.id.value] = std::move(c);
        break;
      }
      case Opcode::kMessage: {
        McapMessage m;
        const std::uint16_t channel = r.u16();
        m.sequence = r.u32();
        m.log_time_ns = r.u64();
        m.publish_time_ns = r.u64();
        m.data = r.rest();
        if (!r.ok()) return "a damaged message";
        const auto it = channels_.find(channel);
        if (it == channels_.end()) return "a message on an unknown channel";
        m.channel = &it->second;
        ++report.messages;
        if (on_message) on_message(m);
        break;
      }
      case Opcode::kAttachment: {
        if (in_chunk) return "an attachment inside a chunk";
        McapAttachment a;
        a.log_time_ns = r.u64();
        r.u64();  // create time
        a.name = r.string();
        a.media_type = r.string();
        a.data = std::string(r.bytes64());
        const std::size_t crc_at = r.position();
        const std::uint32_t crc = r.u32();
        if (!r.ok()) return "a damaged attachment";
        if (crc != 0 && internal::crc32Update(0, content.substr(0, crc_at)) != crc) return "an attachment failing its CRC";
        attachments_.push_back(std::move(a));
        break;
      }
      case Opcode::kMetadata: {
        std::string name(r.string());
        auto entries = r.stringMap();
        if (!r.ok()) return "damaged metadata";
        metadata_.emplace_back(std::move(name), std::move(entries));
        break;
      }
      default:
        break;  // message indexes and records of later versions: nothing to deliver
    }
  }
  return {};
}

}  // namespace parallax::recording
