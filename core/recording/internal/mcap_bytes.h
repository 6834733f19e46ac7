#pragma once
// Byte-level pieces of the MCAP format shared by the writer and the reader: opcodes, the
// little-endian encoding of the specification's field types, and CRC-32. Specification:
// https://mcap.dev/spec (record layouts quoted beside each field in mcap_writer.cpp).

#include <cstdint>
#include <map>
#include <string>
#include <string_view>

namespace parallax::recording::internal {

/// "\x89MCAP0\r\n": the leading and trailing magic of every MCAP file (major version '0').
inline constexpr std::string_view kMcapMagic{"\x89MCAP0\r\n", 8};

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// opcode (1 byte) + content length (uint64) before every record's content.
inline constexpr std::size_t kRecordPrefixBytes = 9;

/// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), as the specification's CRC fields and
/// zlib's crc32(). `crc` is a running value: start from 0 and feed the bytes in order.
std::uint32_t crc32Update(std::uint32_t crc, std::string_view bytes);

/// Appends the specification's serialisations (little-endian fixed-width integers, uint32
/// length-prefixed strings and maps) to a byte string.
class ByteWriter {
 public:
  explicit ByteWriter(std::string& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u16(std::uint16_t v) { fixed(v, 2); }
  void u32(std::uint32_t v) { fixed(v, 4); }
  void u64(std::uint64_t v) { fixed(v, 8); }
  void string(std::string_view s);
  void bytes32(std::string_view b) { string(b); }  // uint32 length-prefixed bytes
  void bytes64(std::string_view b);                // uint64 length-prefixed bytes
  void raw(std::string_view b) { out_.append(b); }
  void stringMap(const std::map<std::string, std::string>& m);

 private:
  void fixed(std::uint64_t v, int bytes);
  std::string& out_;
};

/// Writes `opcode`, the content's length and the content.
void appendRecord(std::string& out, Opcode opcode, std::string_view content);

/// Reads the same serialisations back; every read is bounds-checked and sets `ok()` false on
/// running off the end (a damaged or cut record), leaving the values zero.
class ByteReader {
 public:
  explicit ByteReader(std::string_view in) : in_(in) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(fixed(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(fixed(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(fixed(4)); }
  std::uint64_t u64() { return fixed(8); }
  std::string_view string();
  std::string_view bytes64();
  std::string_view rest();
  /// The next n bytes as they are.
  std::string_view take(std::uint64_t n);
  std::map<std::string, std::string> stringMap();
  bool ok() const { return ok_; }
  std::size_t position() const { return pos_; }

 private:
  std::uint64_t fixed(int bytes);
  std::string_view in_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace parallax::recording::internal
