#pragma once
// A checked view of one YAML mapping: every read names its key, type and range; finish()
// rejects any key that nothing read. The scenario loader and every other loader of a YAML file
// (experiments, the bridge) read through it, so that they all fail with the same one-line messages.

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "levyswarm/config/loader.h"

namespace levyswarm::config::internal {

/// text with control characters as \xNN, so that an error quoting the input stays one line.
inline std::string printable(std::string_view text) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  for (unsigned char c : text) {
    if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

/// "FILE:LINE: KEY: problem", leaving out an empty file, a line <= 0 and an empty key; one line.
std::string located(std::string_view file, int line, std::string_view key, std::string_view problem);

/// text without leading and trailing blanks.
std::string trimmed(std::string_view text);

/// Allowed interval of a number; open ends exclude the bound.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  /// "a number in [0, 1]", or with noun "an integer": "an integer >= 1".
  std::string describe(std::string_view noun = "a number") const;
  bool contains(double v) const;
};
Range positive();                     // (0, inf)
Range non_negative();                 // [0, inf)
Range closed(double lo, double hi);   // [lo, hi]
Range left_open(double lo, double hi);  // (lo, hi]

class Section {
 public:
  /// node must be a map (or null: an absent section reads as empty) with no key given twice.
  Section(YAML::Node node, std::shared_ptr<const std::string> file, std::string path);

  bool has(std::string_view key) const;
  /// A nested map; absent gives an empty section. Marks the key as read.
  Section child(std::string_view key);
  /// The raw node of a key (marked as read); for lists.
  YAML::Node raw(std::string_view key);

  void read(std::string_view key, double& out, const Range& range);
  void read(std::string_view key, int& out, const Range& range);
  void read(std::string_view key, uint64_t& out);
  void read(std::string_view key, bool& out);
  void read(std::string_view key, std::string& out, std::initializer_list<std::string_view> allowed);
  void read(std::string_view key, std::string& out, const std::vector<std::string_view>& allowed);
  void read(std::string_view key, std::vector<double>& out, const Range& each);

  /// Throws if a key was never read, listing the keys this section accepts.
  void finish() const;

  /// Throws ConfigError "FILE:LINE: PATH.KEY: message".
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  /// The same with the line of `at` (e.g. an item of a list) instead of the key's.
  [[noreturn]] void fail_at(const YAML::Node& at, std::string_view key, const std::string& message) const;
  std::string key_path(std::string_view key) const;
  const std::shared_ptr<const std::string>& file() const { return file_; }

 private:
  YAML::Node get(std::string_view key) const;
  std::optional<YAML::Node> scalar(std::string_view key, const char* what);
  int line_of(std::string_view key) const;

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
  std::set<std::string, std::less<>> read_;
};

/// Parses YAML text; a syntax error is a ConfigError "FILE:LINE: not valid YAML: ...".
YAML::Node load_document(std::string_view yaml, const std::string& file);

/// Throws ConfigError "FILE:LINE: PATH.KEY: given twice (first on line N)" for the first key
/// that occurs twice in one mapping of node, at any depth (yaml-cpp keeps both and reads the
/// first). Section checks its own mapping; this is for values read raw.
void check_unique_keys(const YAML::Node& node, const std::string& file, const std::string& path);

/// The components of a dotted key path ("controller.potential_field.k_rep"); throws
/// ConfigError (key = the path) for an empty path or an empty component.
std::vector<std::string> split_key_path(std::string_view dotted);

/// Sets root's value at the dotted path to value, creating the maps on the way that are absent
/// (or null). Throws ConfigError (key = the path) where the way crosses a value that is not a
/// mapping. A null or undefined root becomes a mapping.
void set_key_path(YAML::Node& root, std::string_view dotted, const YAML::Node& value);

}  // namespace levyswarm::config::internal
