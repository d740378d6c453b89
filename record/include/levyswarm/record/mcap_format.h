#pragma once
// Constants and little-endian field helpers of the MCAP format, shared by writer and reader.

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace levyswarm::record::mcap {

/// "\x89MCAP0\r\n": starts and ends every file.
inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// CRC-32 (IEEE 802.3, as zlib's crc32) of data, continuing from crc.
uint32_t crc32(uint32_t crc, std::string_view data);

template <class T>
void put_le(std::string& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<char>((static_cast<uint64_t>(v) >> (8 * i)) & 0xff));
}
inline void put_string(std::string& out, std::string_view s) {
  put_le<uint32_t>(out, static_cast<uint32_t>(s.size()));
  out.append(s);
}
/// A record: opcode, u64 length, content.
inline void put_record(std::string& out, Op op, std::string_view content) {
  out.push_back(static_cast<char>(op));
  put_le<uint64_t>(out, content.size());
  out.append(content);
}

}  // namespace levyswarm::record::mcap
