#include "levyswarm/record/mcap_reader.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "levyswarm/record/mcap_format.h"

namespace levyswarm::record {

using namespace mcap;

namespace {

// Bounds-checked little-endian field reader over one record's content.
class Cursor {
 public:
  Cursor(std::string_view s, const std::string& what) : s_(s), what_(what) {}
  template <class T>
  T get() {
    need(sizeof(T));
    uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      v |= static_cast<uint64_t>(static_cast<unsigned char>(s_[pos_ + i])) << (8 * i);
    pos_ += sizeof(T);
    return static_cast<T>(v);
  }
  std::string_view bytes(std::size_t n) {
    need(n);
    auto v = s_.substr(pos_, n);
    pos_ += n;
    return v;
  }
  std::string string() { return std::string(bytes(get<uint32_t>())); }
  std::string_view rest() { return bytes(s_.size() - pos_); }
  bool done() const { return pos_ >= s_.size(); }

 private:
  void need(std::size_t n) {
    if (s_.size() - pos_ < n) throw BadRecording(what_ + ": a record is shorter than its fields");
  }
  std::string_view s_;
  std::size_t pos_ = 0;
  const std::string& what_;
};

}  // namespace

McapReader::McapReader(const std::filesystem::path& path, bool allow_partial) : file_(path.string()) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BadRecording(file_ + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  bytes_ = ss.str();
  const std::string_view all(bytes_);
  if (all.substr(0, kMagic.size()) != kMagic) throw BadRecording(file_ + ": not an MCAP file (bad magic)");
  const bool has_end = all.size() >= 2 * kMagic.size() + 29 &&
                       all.substr(all.size() - kMagic.size()) == kMagic;
  if (!has_end && !allow_partial)
    throw BadRecording(file_ + ": truncated MCAP file (no closing magic; a recording that was not closed?)");

  // The data section: records from after the magic up to Data End (or the end of a partial file).
  std::size_t pos = kMagic.size();
  bool data_end = false;
  while (pos + 9 <= all.size()) {
    const auto op = static_cast<uint8_t>(all[pos]);
    Cursor len(all.substr(pos + 1, 8), file_);
    const uint64_t n = len.get<uint64_t>();
    if (n > all.size() - pos - 9) {
      if (allow_partial && !has_end) break;  // the record being written when the writer died
      throw BadRecording(file_ + ": record at byte " + std::to_string(pos) + " runs past the end");
    }
    const std::string_view content = all.substr(pos + 9, n);
    if (op == kDataEnd) {
      Cursor c(content, file_);
      const uint32_t crc = c.get<uint32_t>();
      if (crc != 0 && crc != crc32(0, all.substr(0, pos)))
        throw BadRecording(file_ + ": data section CRC mismatch");
      pos += 9 + n;
      data_end = true;
      break;
    }
    if (op == kFooter) break;
    parse_records(all.substr(pos, 9 + n), false);
    pos += 9 + n;
  }
  if (!data_end && !(allow_partial && !has_end))
    throw BadRecording(file_ + ": no Data End record");

  complete_ = has_end && data_end;
  read_bytes_ = complete_ ? bytes_.size() : pos;
  if (complete_) {
    // Footer: the last 20 bytes of content before the magic.
    const std::size_t footer = all.size() - kMagic.size() - 29;
    if (static_cast<uint8_t>(all[footer]) != kFooter) throw BadRecording(file_ + ": no footer");
    Cursor f(all.substr(footer + 9, 20), file_);
    const uint64_t summary_start = f.get<uint64_t>();
    f.get<uint64_t>();  // summary_offset_start
    const uint32_t crc = f.get<uint32_t>();
    if (summary_start != 0) {
      if (summary_start > footer) throw BadRecording(file_ + ": summary starts past the footer");
      if (crc != 0 && crc != crc32(0, all.substr(summary_start, footer + 25 - summary_start)))
        throw BadRecording(file_ + ": summary CRC mismatch");
      for (std::size_t p = summary_start; p < footer;) {
        Cursor h(all.substr(p, 9), file_);
        const auto op = h.get<uint8_t>();
        const uint64_t n = h.get<uint64_t>();
        if (n > footer - p - 9) throw BadRecording(file_ + ": summary record runs past the footer");
        if (op == kStatistics) {
          Cursor c(all.substr(p + 9, n), file_);
          statistics_.message_count = c.get<uint64_t>();
          c.get<uint16_t>();
          c.get<uint32_t>();
          c.get<uint32_t>();
          c.get<uint32_t>();
          statistics_.chunk_count = c.get<uint32_t>();
          statistics_.message_start_ns = c.get<uint64_t>();
          statistics_.message_end_ns = c.get<uint64_t>();
          Cursor m(c.bytes(c.get<uint32_t>()), file_);
          while (!m.done()) {
            const auto ch = m.get<uint16_t>();
            statistics_.channel_message_counts[ch] = m.get<uint64_t>();
          }
        }
        p += 9 + n;
      }
      if (statistics_.message_count != messages_.size())
        throw BadRecording(file_ + ": statistics count " + std::to_string(statistics_.message_count) +
                                 " messages, the file holds " + std::to_string(messages_.size()));
      return;
    }
  }
  // No summary: statistics from what was read.
  statistics_ = {};
  statistics_.message_count = messages_.size();
  for (std::size_t i = 0; i < messages_.size(); ++i) {
    const auto& m = messages_[i];
    if (i == 0) statistics_.message_start_ns = statistics_.message_end_ns = m.log_time_ns;
    statistics_.message_start_ns = std::min(statistics_.message_start_ns, m.log_time_ns);
    statistics_.message_end_ns = std::max(statistics_.message_end_ns, m.log_time_ns);
    ++statistics_.channel_message_counts[m.channel_id];
  }
}

void McapReader::parse_records(std::string_view records, bool in_chunk) {
  std::size_t pos = 0;
  while (pos < records.size()) {
    Cursor h(records.substr(pos, 9), file_);
    const auto op = h.get<uint8_t>();
    const uint64_t n = h.get<uint64_t>();
    if (n > records.size() - pos - 9)
      throw BadRecording(file_ + (in_chunk ? ": a chunk's record" : ": a record") + " runs past its end");
    Cursor c(records.substr(pos + 9, n), file_);
    switch (op) {
      case kHeader:
        if (in_chunk) throw BadRecording(file_ + ": a header inside a chunk");
        break;
      case kSchema: {
        McapSchema s;
        s.id = c.get<uint16_t>();
        s.name = c.string();
        s.encoding = c.string();
        s.data = c.string();
        if (s.id == 0) throw BadRecording(file_ + ": schema id 0 is reserved");
        schemas_[s.id] = s;
        break;
      }
      case kChannel: {
        McapChannel ch;
        ch.id = c.get<uint16_t>();
        ch.schema_id = c.get<uint16_t>();
        ch.topic = c.string();
        ch.message_encoding = c.string();
        Cursor m(c.bytes(c.get<uint32_t>()), file_);
        while (!m.done()) {
          std::string k = m.string();
          ch.metadata[k] = m.string();
        }
        if (ch.schema_id != 0 && !schemas_.count(ch.schema_id))
          throw BadRecording(file_ + ": channel " + ch.topic + " before its schema");
        channels_[ch.id] = ch;
        break;
      }
      case kMessage: {
        McapMessage m;
        m.channel_id = c.get<uint16_t>();
        m.sequence = c.get<uint32_t>();
        m.log_time_ns = c.get<uint64_t>();
        m.publish_time_ns = c.get<uint64_t>();
        m.data = c.rest();
        if (!channels_.count(m.channel_id))
          throw BadRecording(file_ + ": a message on channel " + std::to_string(m.channel_id) +
                                   " before the channel");
        messages_.push_back(m);
        break;
      }
      case kChunk: {
        if (in_chunk) throw BadRecording(file_ + ": a chunk inside a chunk");
        c.get<uint64_t>();
        c.get<uint64_t>();
        const uint64_t size = c.get<uint64_t>();
        const uint32_t crc = c.get<uint32_t>();
        const std::string compression = c.string();
        if (!compression.empty())
          throw BadRecording(file_ + ": chunk compression '" + compression + "' is not supported");
        const std::string_view inner = c.bytes(c.get<uint64_t>());
        if (inner.size() != size) throw BadRecording(file_ + ": chunk size mismatch");
        if (crc != 0 && crc != crc32(0, inner)) throw BadRecording(file_ + ": chunk CRC mismatch");
        parse_records(inner, true);
        break;
      }
      default:
        break;  // indexes, attachments, metadata: not needed to read the messages
    }
    pos += 9 + n;
  }
}

}  // namespace levyswarm::record
