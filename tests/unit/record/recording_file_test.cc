#include "recording_file.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "levyswarm/record/mcap_writer.h"

namespace levyswarm::record {
namespace {

namespace fs = std::filesystem;

fs::path temp_path(const std::string& name) {
  return fs::temp_directory_path() / ("levyswarm_recording_file_test_" + std::to_string(::getpid()) + "_" + name);
}

// 100 messages one simulated second apart (log times 0 .. 99 s) over small chunks.
std::string write_sample(const fs::path& p) {
  McapWriterOptions o;
  o.chunk_size_bytes = 256;
  McapWriter w(p, o);
  const uint16_t s = w.add_schema("pkg/msg/A", "ros2idl", "module pkg { module msg { struct A { int32 x; }; }; };");
  const uint16_t c = w.add_channel(s, "rt/a", "cdr");
  for (uint32_t i = 0; i < 100; ++i) w.write(c, i, i * 1'000'000'000ull, i * 1'000'000'000ull, std::string("\0\1\0\0abcd", 8));
  w.close();
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void cut(const fs::path& p, const std::string& bytes, std::size_t n) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes.substr(0, n);
}

TEST(OpenRecording, ACompleteFileOpensWithoutANote) {
  const auto p = temp_path("whole.mcap");
  write_sample(p);
  const auto dut = open_recording(p, false);
  EXPECT_TRUE(dut.reader->complete());
  EXPECT_EQ(dut.reader->messages().size(), 100u);
  EXPECT_TRUE(dut.partial_note.empty());
  fs::remove(p);
}

TEST(OpenRecording, ATruncatedFileIsRefusedAndSaysWhatAllowPartialWouldRecover) {
  const auto p = temp_path("cut.mcap");
  const std::string bytes = write_sample(p);
  cut(p, bytes, bytes.size() / 2);
  try {
    open_recording(p, false);
    FAIL() << "a truncated recording was opened";
  } catch (const BadRecording& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("truncated"), std::string::npos) << what;
    EXPECT_NE(what.find("--allow-partial"), std::string::npos) << what;
    EXPECT_NE(what.find(" messages, t = 0.00 .. "), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "not one line: " << what;
  }
  fs::remove(p);
}

TEST(OpenRecording, AllowedAPartialFileGivesWhatIsThereAndSaysHowMuch) {
  const auto p = temp_path("half.mcap");
  const std::string bytes = write_sample(p);
  cut(p, bytes, bytes.size() / 2);
  const auto dut = open_recording(p, true);
  ASSERT_TRUE(dut.reader);
  EXPECT_FALSE(dut.reader->complete());
  const std::size_t n = dut.reader->messages().size();
  EXPECT_GT(n, 10u);
  EXPECT_LT(n, 100u);
  // The note counts what the reader holds: n messages, the last one at n - 1 s.
  const std::string want = std::to_string(n) + " messages, t = 0.00 .. " + std::to_string(n - 1) + ".00 simulated s";
  EXPECT_NE(dut.partial_note.find(want), std::string::npos) << dut.partial_note;
  EXPECT_NE(dut.partial_note.find(" of " + std::to_string(bytes.size() / 2) + " bytes"), std::string::npos)
      << dut.partial_note;
  EXPECT_LT(dut.reader->read_bytes(), bytes.size() / 2);
  fs::remove(p);
}

TEST(OpenRecording, ACorruptFileIsAnErrorEvenWhenPartialIsAllowed) {
  const auto p = temp_path("junk.mcap");
  cut(p, std::string("this is not a recording at all, not even its start"), 40);
  EXPECT_THROW(open_recording(p, true), BadRecording);
  fs::remove(p);
}

}  // namespace
}  // namespace levyswarm::record
