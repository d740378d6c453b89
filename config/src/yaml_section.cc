#include "levyswarm/config/yaml_section.h"

#include <charconv>
#include <map>
#include <sstream>

namespace levyswarm::config::internal {

namespace {
std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
std::string join_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// The keys of one mapping, each once; yaml-cpp keeps a repeated key and reads its first value.
void check_keys_once(const YAML::Node& map, const std::string& file, const std::string& path) {
  std::map<std::string, int, std::less<>> first_line;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) continue;
    const int line = kv.first.Mark().line + 1;
    const auto [it, fresh] = first_line.emplace(kv.first.Scalar(), line);
    if (!fresh)
      throw ConfigError(file, line, join_path(path, kv.first.Scalar()),
                        "key given twice in one mapping (first on line " + std::to_string(it->second) + ")");
  }
}

}  // namespace

std::string located(std::string_view file, int line, std::string_view key, std::string_view problem) {
  std::string out(file);
  if (!out.empty() && line > 0) out += ":" + std::to_string(line);
  if (!out.empty()) out += ": ";
  if (!key.empty()) out += std::string(key) + ": ";
  out += problem;
  return printable(out);
}

std::string trimmed(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return "";
  const std::size_t last = text.find_last_not_of(" \t");
  return std::string(text.substr(first, last - first + 1));
}

std::string Range::describe(std::string_view noun) const {
  const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
  const std::string n(noun);
  if (lo_inf && hi_inf) return n + " (finite)";
  if (hi_inf) return n + (lo_open ? " > " : " >= ") + number_text(lo);
  if (lo_inf) return n + (hi_open ? " < " : " <= ") + number_text(hi);
  return n + " in " + (lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) +
         (hi_open ? ")" : "]");
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

Range positive() { return Range{0.0, std::numeric_limits<double>::infinity(), true, false}; }
Range non_negative() { return Range{0.0, std::numeric_limits<double>::infinity(), false, false}; }
Range closed(double lo, double hi) { return Range{lo, hi, false, false}; }
Range left_open(double lo, double hi) { return Range{lo, hi, true, false}; }

Section::Section(YAML::Node node, std::shared_ptr<const std::string> file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap())
    fail("", "expected a mapping of keys to values");
  if (node_ && node_.IsMap()) check_keys_once(node_, *file_, path_);
}

std::string Section::key_path(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  if (key.empty()) return path_;
  return path_ + "." + std::string(key);
}

int Section::line_of(std::string_view key) const {
  if (!node_ || !node_.IsMap()) return node_ ? node_.Mark().line + 1 : 0;
  if (!key.empty()) {
    for (const auto& kv : node_)
      if (kv.first.Scalar() == key) return kv.first.Mark().line + 1;
  }
  return node_.Mark().line + 1;
}

void Section::fail(std::string_view key, const std::string& message) const {
  throw ConfigError(*file_, line_of(key), key_path(key), message);
}

void Section::fail_at(const YAML::Node& at, std::string_view key, const std::string& message) const {
  throw ConfigError(*file_, at.Mark().line + 1, key_path(key), message);
}

// Const access: yaml-cpp's non-const operator[] inserts the key it looks up.
YAML::Node Section::get(std::string_view key) const {
  const YAML::Node& n = node_;
  return n[std::string(key)];
}

bool Section::has(std::string_view key) const {
  return node_ && node_.IsMap() && get(key);
}

Section Section::child(std::string_view key) {
  read_.emplace(key);
  if (!has(key)) return Section(YAML::Node(), file_, key_path(key));
  YAML::Node n = get(key);
  if (!n.IsMap() && !n.IsNull()) fail(key, "expected a mapping of keys to values");
  return Section(n, file_, key_path(key));
}

YAML::Node Section::raw(std::string_view key) {
  read_.emplace(key);
  return has(key) ? get(key) : YAML::Node(YAML::NodeType::Undefined);
}

std::optional<YAML::Node> Section::scalar(std::string_view key, const char* what) {
  read_.emplace(key);
  if (!has(key)) return std::nullopt;
  YAML::Node n = get(key);
  if (!n.IsScalar()) fail(key, std::string("expected ") + what);
  return n;
}

void Section::read(std::string_view key, double& out, const Range& range) {
  const std::optional<YAML::Node> n = scalar(key, range.describe().c_str());
  if (!n) return;
  const std::string& text = n->Scalar();
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size())
    fail(key, "expected " + range.describe() + ", got '" + printable(text) + "'");
  if (!range.contains(v)) fail(key, "expected " + range.describe() + ", got " + text);
  out = v;
}

void Section::read(std::string_view key, int& out, const Range& range) {
  const std::optional<YAML::Node> n = scalar(key, "an integer");
  if (!n) return;
  const std::string& text = n->Scalar();
  long long v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  const std::string allowed = range.describe("an integer");
  if (ec != std::errc() || end != text.data() + text.size())
    fail(key, "expected " + allowed + ", got '" + printable(text) + "'");
  if (!range.contains(static_cast<double>(v)) || v > std::numeric_limits<int>::max() ||
      v < std::numeric_limits<int>::min())
    fail(key, "expected " + allowed + ", got " + text);
  out = static_cast<int>(v);
}

void Section::read(std::string_view key, uint64_t& out) {
  const std::optional<YAML::Node> n = scalar(key, "a non-negative integer");
  if (!n) return;
  const std::string& text = n->Scalar();
  uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size())
    fail(key, "expected a non-negative integer below 2^64, got '" + printable(text) + "'");
  out = v;
}

void Section::read(std::string_view key, bool& out) {
  const std::optional<YAML::Node> n = scalar(key, "true or false");
  if (!n) return;
  const std::string& t = n->Scalar();
  if (t == "true" || t == "True" || t == "yes" || t == "on") {
    out = true;
  } else if (t == "false" || t == "False" || t == "no" || t == "off") {
    out = false;
  } else {
    fail(key, "expected true or false, got '" + printable(t) + "'");
  }
}

void Section::read(std::string_view key, std::string& out,
                   std::initializer_list<std::string_view> allowed) {
  read(key, out, std::vector<std::string_view>(allowed));
}

void Section::read(std::string_view key, std::string& out, const std::vector<std::string_view>& allowed) {
  std::string list;
  for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
  const std::optional<YAML::Node> n = scalar(key, ("one of: " + list).c_str());
  if (!n) return;
  for (auto a : allowed) {
    if (n->Scalar() == a) {
      out = n->Scalar();
      return;
    }
  }
  fail(key, "expected one of: " + list + "; got '" + n->Scalar() + "'");
}

void Section::read(std::string_view key, std::vector<double>& out, const Range& each) {
  read_.emplace(key);
  if (!has(key)) return;
  YAML::Node n = get(key);
  if (!n.IsSequence()) fail(key, "expected a list of numbers");
  std::vector<double> values;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) fail(key, "item " + std::to_string(i) + ": expected a number");
    const std::string& text = n[i].Scalar();
    double v = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size() || !each.contains(v))
      fail(key, "item " + std::to_string(i) + ": expected " + each.describe() + ", got '" +
                    text + "'");
    values.push_back(v);
  }
  out = std::move(values);
}

void Section::finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string& k = kv.first.Scalar();
    if (read_.count(k)) continue;
    std::string allowed;
    for (const auto& r : read_) allowed += (allowed.empty() ? "" : ", ") + r;
    throw ConfigError(*file_, kv.first.Mark().line + 1, key_path(k),
                      "unknown key (allowed here: " + allowed + ")");
  }
}

YAML::Node load_document(std::string_view yaml, const std::string& file) {
  try {
    return YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, e.mark.line + 1, "", "not valid YAML: " + e.msg);
  }
}

void check_unique_keys(const YAML::Node& node, const std::string& file, const std::string& path) {
  if (node.IsMap()) {
    check_keys_once(node, file, path);
    for (const auto& kv : node) check_unique_keys(kv.second, file, join_path(path, kv.first.Scalar()));
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check_unique_keys(node[i], file, path + "[" + std::to_string(i) + "]");
  }
}

std::vector<std::string> split_key_path(std::string_view dotted) {
  std::vector<std::string> parts;
  std::size_t pos = 0;
  for (;;) {
    const std::size_t dot = dotted.find('.', pos);
    parts.emplace_back(dotted.substr(pos, dot == std::string_view::npos ? std::string_view::npos : dot - pos));
    if (parts.back().empty())
      throw ConfigError("", 0, dotted, "expected a dotted key such as controller.potential_field.k_rep");
    if (dot == std::string_view::npos) return parts;
    pos = dot + 1;
  }
}

void set_key_path(YAML::Node& root, std::string_view dotted, const YAML::Node& value) {
  const std::vector<std::string> parts = split_key_path(dotted);
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError("", 0, dotted, "the document is not a mapping of keys");
  // yaml-cpp: `a = b` assigns b's value into a's node; reset() rebinds a to b's node.
  YAML::Node at;
  at.reset(root);
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    walked = join_path(walked, parts[i]);
    YAML::Node next = at[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      next = YAML::Node(YAML::NodeType::Map);
    } else if (!next.IsMap()) {
      throw ConfigError("", 0, dotted,
                        walked + " holds " + (next.IsSequence() ? "a list" : "a value") +
                            ", not a mapping of keys");
    }
    at.reset(next);
  }
  at[parts.back()] = value;
}

}  // namespace levyswarm::config::internal
