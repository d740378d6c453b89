#pragma once
// Results and recordings are written atomically: into a temporary file beside the target, then
// fsync and rename, so a crash leaves either the old file or the complete new one.

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace levyswarm::sim {

class AtomicFile {
 public:
  /// Opens "<path>.tmp.<pid>" for writing; throws std::runtime_error naming the path.
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();  ///< removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view text);
  std::FILE* stream() { return file_; }
  /// Flushes, fsyncs and renames onto the target path; throws std::runtime_error on failure.
  void commit();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

/// Writes the whole text atomically.
void write_file_atomically(const std::filesystem::path& path, std::string_view text);

/// The whole file, byte for byte; none where it cannot be opened (the caller says what it was).
std::optional<std::string> read_file(const std::filesystem::path& path);

}  // namespace levyswarm::sim
