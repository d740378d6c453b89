#pragma once
// A small MCAP writer (https://mcap.dev/spec, version 0): chunked, uncompressed, with message
// indexes after every chunk, a chunk index, statistics and summary offsets, so that readers can
// seek. Pure C++: no DDS here; the bus recorder feeds it raw CDR payloads.
//
// The file is written as "<path>.part" and renamed onto path by close() after an fsync, so a
// finished recording is never truncated. A process killed before close() leaves "<path>.part":
// every chunk flushed by then is complete and a reader that scans records (McapReader with
// allow_partial, `mcap recover`) gets them back; only the summary and footer are missing.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace levyswarm::record {

struct McapWriterOptions {
  std::string profile = "ros2";        ///< Header.profile: the well-known profile of ROS 2 bags
  std::string library = "levyswarm";   ///< Header.library
  std::size_t chunk_size_bytes = 1u << 20;  ///< a chunk is closed once its records exceed this
};

class McapWriter {
 public:
  /// Opens "<path>.part"; throws std::runtime_error naming the file.
  explicit McapWriter(std::filesystem::path path, McapWriterOptions options = {});
  /// Without close(): the partial file is left as it is (a documented recoverable partial).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Registers a schema (e.g. name "levyswarm_msgs/msg/Sensors", encoding "ros2idl"); returns
  /// its id (1, 2, ...).
  uint16_t add_schema(const std::string& name, const std::string& encoding, std::string_view data);
  /// Registers a channel on topic; returns its id (0, 1, ...).
  uint16_t add_channel(uint16_t schema_id, const std::string& topic,
                       const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata = {});
  /// One message; times in nanoseconds (the recorder uses simulated time).
  void write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
             uint64_t publish_time_ns, std::string_view data);
  /// Writes the last chunk, the summary, the footer and the closing magic, fsyncs and renames
  /// onto the target path. Throws std::runtime_error on an I/O error.
  void close();

  uint64_t message_count() const { return message_count_; }
  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& partial_path() const { return part_; }

 private:
  struct Channel {
    uint16_t schema_id;
    std::string topic;
    std::string message_encoding;
    std::map<std::string, std::string> metadata;
  };
  struct Schema {
    std::string name;
    std::string encoding;
    std::string data;
  };
  void put(std::string_view bytes);  // to the file, into the data section's CRC
  void flush_chunk();

  std::filesystem::path path_;
  std::filesystem::path part_;
  McapWriterOptions options_;
  std::FILE* file_ = nullptr;
  uint64_t offset_ = 0;     // bytes written so far
  uint32_t data_crc_ = 0;   // running CRC-32 of the data section
  bool closed_ = false;

  std::vector<Schema> schemas_;    // id - 1
  std::vector<Channel> channels_;  // id
  std::string chunk_;              // the open chunk's records
  uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  bool chunk_has_messages_ = false;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_entries_;
  std::string chunk_indexes_;      // Chunk Index records, for the summary
  uint32_t chunk_count_ = 0;

  uint64_t message_count_ = 0;
  uint64_t start_ns_ = 0, end_ns_ = 0;
  std::map<uint16_t, uint64_t> channel_counts_;
};

}  // namespace levyswarm::record
