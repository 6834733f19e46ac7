#include "core/recording/internal/mcap_bytes.h"

#include <array>

namespace parallax::recording::internal {
namespace {

constexpr std::array<std::uint32_t, 256> makeCrcTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = makeCrcTable();

}  // namespace

std::uint32_t crc32Update(std::uint32_t crc, std::string_view bytes) {
  std::uint32_t c = crc ^ 0xFFFFFFFFU;
  for (const char ch : bytes) c = kCrcTable[(c ^ static_cast<std::uint8_t>(ch)) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

void ByteWriter::fixed(std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
}

void ByteWriter::string(std::string_view s) {
  u32(static_cast<std::uint32_t>(s.size()));
  out_.append(s);
}

void ByteWriter::bytes64(std::string_view b) {
  u64(b.size());
  out_.append(b);
}

void ByteWriter::stringMap(const std::map<std::string, std::string>& m) {
  std::string body;
  ByteWriter entries(body);
  for (const auto& [key, value] : m) {
    entries.string(key);
    entries.string(value);
  }
  string(body);
}

void appendRecord(std::string& out, Opcode opcode, std::string_view content) {
  ByteWriter w(out);
  w.u8(static_cast<std::uint8_t>(opcode));
  w.u64(content.size());
  w.raw(content);
}

std::string_view ByteReader::take(std::uint64_t n) {
  if (!ok_ || n > in_.size() - pos_) {
    ok_ = false;
    return {};
  }
  const std::string_view out = in_.substr(pos_, n);
  pos_ += n;
  return out;
}

std::uint64_t ByteReader::fixed(int bytes) {
  const std::string_view b = take(static_cast<std::uint64_t>(bytes));
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < b.size(); ++i) v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(b[i])) << (8 * i);
  return v;
}

std::string_view ByteReader::string() { return take(u32()); }
std::string_view ByteReader::bytes64() { return take(u64()); }
std::string_view ByteReader::rest() { return take(in_.size() - pos_); }

std::map<std::string, std::string> ByteReader::stringMap() {
  ByteReader entries(take(u32()));
  std::map<std::string, std::string> m;
  while (ok_ && entries.ok() && entries.position() < entries.in_.size()) {
    const std::string key(entries.string());
    m[key] = std::string(entries.string());
  }
  if (!entries.ok()) ok_ = false;
  return m;
}

}  // namespace parallax::recording::internal
