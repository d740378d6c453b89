#include "levyswarm/sim/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

namespace levyswarm::sim {

namespace {
std::runtime_error io_error(const std::filesystem::path& p, const char* what) {
  return std::runtime_error(p.string() + ": " + what + ": " + std::strerror(errno));
}
}  // namespace

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  tmp_ = path_;
  tmp_ += ".tmp." + std::to_string(::getpid());
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (!file_) throw io_error(tmp_, "cannot create");
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!committed_) std::remove(tmp_.c_str());
}

void AtomicFile::write(std::string_view text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size())
    throw io_error(tmp_, "cannot write");
}

void AtomicFile::commit() {
  if (std::fflush(file_) != 0) throw io_error(tmp_, "cannot write");
  if (::fsync(::fileno(file_)) != 0) throw io_error(tmp_, "cannot sync");
  if (std::fclose(file_) != 0) {
    file_ = nullptr;
    throw io_error(tmp_, "cannot close");
  }
  file_ = nullptr;
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) throw io_error(path_, "cannot rename into");
  committed_ = true;
  // The rename itself is durable only once the directory is synced.
  const auto dir = path_.has_parent_path() ? path_.parent_path() : std::filesystem::path(".");
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view text) {
  AtomicFile f(path);
  f.write(text);
  f.commit();
}

std::optional<std::string> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace levyswarm::sim
