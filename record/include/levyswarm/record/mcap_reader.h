#pragma once
// Reads an MCAP file written by McapWriter (or any uncompressed MCAP): schemas, channels, every
// message in file order, and the summary's statistics. Checks the magic, the record framing and
// every CRC; a bad file gives a std::runtime_error naming it and what is wrong.

#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace levyswarm::record {

/// A file that is not a readable, complete MCAP recording: bad input, not a runtime failure.
class BadRecording : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct McapSchema {
  uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;
};

struct McapChannel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  std::map<std::string, std::string> metadata;
};

struct McapMessage {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;
  uint64_t publish_time_ns = 0;
  std::string_view data;  ///< into the reader's buffer: valid while the reader lives
};

struct McapStatistics {
  uint64_t message_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_ns = 0;
  uint64_t message_end_ns = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

class McapReader {
 public:
  /// Reads and checks the whole file; throws BadRecording. allow_partial: a file without footer
  /// (a recorder killed before close(), "<file>.part", a copy cut short) gives every record up to
  /// the last complete chunk.
  explicit McapReader(const std::filesystem::path& path, bool allow_partial = false);

  const std::map<uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<uint16_t, McapChannel>& channels() const { return channels_; }
  /// Every message, in file order (the recorder writes them as they arrive).
  const std::vector<McapMessage>& messages() const { return messages_; }
  /// From the summary; computed from the messages for a partial file.
  const McapStatistics& statistics() const { return statistics_; }
  bool complete() const { return complete_; }
  /// Bytes of the file that held complete records (all of it for a complete file).
  std::size_t read_bytes() const { return read_bytes_; }
  std::size_t file_bytes() const { return bytes_.size(); }

 private:
  void parse_records(std::string_view records, bool in_chunk);
  std::string file_;
  std::string bytes_;
  std::map<uint16_t, McapSchema> schemas_;
  std::map<uint16_t, McapChannel> channels_;
  std::vector<McapMessage> messages_;
  McapStatistics statistics_;
  bool complete_ = false;
  std::size_t read_bytes_ = 0;
};

}  // namespace levyswarm::record
