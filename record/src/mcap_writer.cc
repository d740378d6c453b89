#include "levyswarm/record/mcap_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "levyswarm/record/mcap_format.h"

namespace levyswarm::record {

using namespace mcap;

namespace {

std::runtime_error io_error(const std::filesystem::path& p, const char* what) {
  return std::runtime_error(p.string() + ": " + what + ": " + std::strerror(errno));
}

std::string schema_record(uint16_t id, const std::string& name, const std::string& encoding,
                          std::string_view data) {
  std::string c;
  put_le<uint16_t>(c, id);
  put_string(c, name);
  put_string(c, encoding);
  put_string(c, data);  // bytes: u32 length prefix, as a string
  std::string r;
  put_record(r, kSchema, c);
  return r;
}

std::string channel_record(uint16_t id, uint16_t schema_id, const std::string& topic,
                           const std::string& encoding,
                           const std::map<std::string, std::string>& metadata) {
  std::string c;
  put_le<uint16_t>(c, id);
  put_le<uint16_t>(c, schema_id);
  put_string(c, topic);
  put_string(c, encoding);
  std::string map;
  for (const auto& [k, v] : metadata) {
    put_string(map, k);
    put_string(map, v);
  }
  put_string(c, map);
  std::string r;
  put_record(r, kChannel, c);
  return r;
}

}  // namespace

McapWriter::McapWriter(std::filesystem::path path, McapWriterOptions options)
    : path_(std::move(path)), options_(std::move(options)) {
  part_ = path_;
  part_ += ".part";
  file_ = std::fopen(part_.c_str(), "wb");
  if (!file_) throw io_error(part_, "cannot create");
  put(kMagic);
  std::string c;
  put_string(c, options_.profile);
  put_string(c, options_.library);
  std::string r;
  put_record(r, kHeader, c);
  put(r);
}

McapWriter::~McapWriter() {
  if (file_) std::fclose(file_);
}

void McapWriter::put(std::string_view bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    throw io_error(part_, "cannot write");
  data_crc_ = crc32(data_crc_, bytes);
  offset_ += bytes.size();
}

uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                std::string_view data) {
  if (schemas_.size() >= 65535) throw std::runtime_error("too many MCAP schemas");
  schemas_.push_back({name, encoding, std::string(data)});
  const auto id = static_cast<uint16_t>(schemas_.size());
  // Into the open chunk, so that a reader streaming the file meets it before its messages.
  chunk_ += schema_record(id, name, encoding, data);
  return id;
}

uint16_t McapWriter::add_channel(uint16_t schema_id, const std::string& topic,
                                 const std::string& message_encoding,
                                 const std::map<std::string, std::string>& metadata) {
  if (schema_id > schemas_.size()) throw std::runtime_error("MCAP channel with an unknown schema");
  if (channels_.size() >= 65535) throw std::runtime_error("too many MCAP channels");
  const auto id = static_cast<uint16_t>(channels_.size());
  channels_.push_back({schema_id, topic, message_encoding, metadata});
  chunk_ += channel_record(id, schema_id, topic, message_encoding, metadata);
  return id;
}

void McapWriter::write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
                       uint64_t publish_time_ns, std::string_view data) {
  if (closed_) throw std::runtime_error("MCAP write after close");
  if (channel_id >= channels_.size()) throw std::runtime_error("MCAP message on an unknown channel");
  chunk_index_entries_[channel_id].emplace_back(log_time_ns, chunk_.size());
  chunk_.push_back(static_cast<char>(kMessage));
  put_le<uint64_t>(chunk_, 2 + 4 + 8 + 8 + data.size());
  put_le<uint16_t>(chunk_, channel_id);
  put_le<uint32_t>(chunk_, sequence);
  put_le<uint64_t>(chunk_, log_time_ns);
  put_le<uint64_t>(chunk_, publish_time_ns);
  chunk_.append(data);
  if (!chunk_has_messages_) {
    chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
    chunk_has_messages_ = true;
  }
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  if (message_count_ == 0) start_ns_ = end_ns_ = log_time_ns;
  start_ns_ = std::min(start_ns_, log_time_ns);
  end_ns_ = std::max(end_ns_, log_time_ns);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_size_bytes) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  const uint64_t chunk_start = offset_;
  std::string c;
  put_le<uint64_t>(c, chunk_start_ns_);
  put_le<uint64_t>(c, chunk_end_ns_);
  put_le<uint64_t>(c, chunk_.size());                      // uncompressed_size
  put_le<uint32_t>(c, crc32(0, chunk_));                   // uncompressed_crc
  put_string(c, "");                                       // compression: none
  put_le<uint64_t>(c, chunk_.size());                      // records, u64 length prefix
  c += chunk_;
  std::string r;
  put_record(r, kChunk, c);
  put(r);
  const uint64_t chunk_length = offset_ - chunk_start;

  // One Message Index per channel of the chunk, right after it.
  const uint64_t index_start = offset_;
  std::map<uint16_t, uint64_t> index_offsets;
  for (const auto& [channel, entries] : chunk_index_entries_) {
    index_offsets[channel] = offset_;
    std::string mc;
    put_le<uint16_t>(mc, channel);
    put_le<uint32_t>(mc, static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      put_le<uint64_t>(mc, t);
      put_le<uint64_t>(mc, off);
    }
    std::string mr;
    put_record(mr, kMessageIndex, mc);
    put(mr);
  }
  const uint64_t index_length = offset_ - index_start;

  std::string ic;
  put_le<uint64_t>(ic, chunk_has_messages_ ? chunk_start_ns_ : 0);
  put_le<uint64_t>(ic, chunk_has_messages_ ? chunk_end_ns_ : 0);
  put_le<uint64_t>(ic, chunk_start);
  put_le<uint64_t>(ic, chunk_length);
  put_le<uint32_t>(ic, static_cast<uint32_t>(index_offsets.size() * 10));
  for (const auto& [channel, off] : index_offsets) {
    put_le<uint16_t>(ic, channel);
    put_le<uint64_t>(ic, off);
  }
  put_le<uint64_t>(ic, index_length);
  put_string(ic, "");
  put_le<uint64_t>(ic, chunk_.size());  // compressed_size (uncompressed: the same)
  put_le<uint64_t>(ic, chunk_.size());
  put_record(chunk_indexes_, kChunkIndex, ic);
  ++chunk_count_;

  chunk_.clear();
  chunk_index_entries_.clear();
  chunk_has_messages_ = false;
  // Flushed chunk by chunk: a killed recorder loses at most the open chunk.
  if (std::fflush(file_) != 0) throw io_error(part_, "cannot write");
}

void McapWriter::close() {
  if (closed_) return;
  flush_chunk();
  std::string de;
  put_le<uint32_t>(de, data_crc_);
  std::string r;
  put_record(r, kDataEnd, de);
  put(r);

  // Summary: schemas, channels, statistics, chunk indexes; each group gets a Summary Offset.
  const uint64_t summary_start = offset_;
  std::string summary;
  std::vector<std::tuple<Op, uint64_t, uint64_t>> groups;
  auto group = [&](Op op, const std::string& records) {
    if (records.empty()) return;
    groups.emplace_back(op, summary_start + summary.size(), records.size());
    summary += records;
  };
  std::string schemas, channels;
  for (std::size_t i = 0; i < schemas_.size(); ++i)
    schemas += schema_record(static_cast<uint16_t>(i + 1), schemas_[i].name, schemas_[i].encoding,
                             schemas_[i].data);
  for (std::size_t i = 0; i < channels_.size(); ++i)
    channels += channel_record(static_cast<uint16_t>(i), channels_[i].schema_id, channels_[i].topic,
                               channels_[i].message_encoding, channels_[i].metadata);
  std::string sc;
  put_le<uint64_t>(sc, message_count_);
  put_le<uint16_t>(sc, static_cast<uint16_t>(schemas_.size()));
  put_le<uint32_t>(sc, static_cast<uint32_t>(channels_.size()));
  put_le<uint32_t>(sc, 0);  // attachments
  put_le<uint32_t>(sc, 0);  // metadata
  put_le<uint32_t>(sc, chunk_count_);
  put_le<uint64_t>(sc, start_ns_);
  put_le<uint64_t>(sc, end_ns_);
  put_le<uint32_t>(sc, static_cast<uint32_t>(channel_counts_.size() * 10));
  for (const auto& [channel, count] : channel_counts_) {
    put_le<uint16_t>(sc, channel);
    put_le<uint64_t>(sc, count);
  }
  std::string stats;
  put_record(stats, kStatistics, sc);
  group(kSchema, schemas);
  group(kChannel, channels);
  group(kStatistics, stats);
  group(kChunkIndex, chunk_indexes_);

  const uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& [op, start, length] : groups) {
    std::string oc;
    oc.push_back(static_cast<char>(op));
    put_le<uint64_t>(oc, start);
    put_le<uint64_t>(oc, length);
    put_record(summary, kSummaryOffset, oc);
  }
  // Footer; its CRC covers the summary and the footer up to the CRC field.
  std::string footer;
  footer.push_back(static_cast<char>(kFooter));
  put_le<uint64_t>(footer, 8 + 8 + 4);
  put_le<uint64_t>(footer, summary_start);
  put_le<uint64_t>(footer, summary_offset_start);
  const uint32_t summary_crc = crc32(crc32(0, summary), footer);
  put_le<uint32_t>(footer, summary_crc);
  put(summary);
  put(footer);
  put(kMagic);

  if (std::fflush(file_) != 0) throw io_error(part_, "cannot write");
  if (::fsync(::fileno(file_)) != 0) throw io_error(part_, "cannot sync");
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) throw io_error(part_, "cannot close");
  if (std::rename(part_.c_str(), path_.c_str()) != 0) throw io_error(path_, "cannot rename into");
  closed_ = true;
  const auto dir = path_.has_parent_path() ? path_.parent_path() : std::filesystem::path(".");
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace levyswarm::record
