#include "levyswarm/record/ros_schemas.h"

#include <set>
#include <vector>

std::string_view levyswarm_idl_text(std::string_view name);  // generated (idl_texts.cc)

namespace levyswarm::record {

std::string ros_name_of_dds_type(std::string_view t) {
  // pkg::msg::dds_::Type_
  const auto a = t.find("::");
  if (a == std::string_view::npos) return {};
  const auto b = t.find("::dds_::", a);
  if (b == std::string_view::npos || t.size() < b + 9 || t.back() != '_') return {};
  const std::string_view pkg = t.substr(0, a);
  const std::string_view kind = t.substr(a + 2, b - a - 2);
  const std::string_view type = t.substr(b + 8, t.size() - b - 9);
  if (pkg.empty() || kind.empty() || type.empty()) return {};
  return std::string(pkg) + "/" + std::string(kind) + "/" + std::string(type);
}

std::string dds_type_of_ros_name(std::string_view n) {
  const auto a = n.find('/');
  const auto b = n.rfind('/');
  if (a == std::string_view::npos || a == b) return {};
  return std::string(n.substr(0, a)) + "::" + std::string(n.substr(a + 1, b - a - 1)) + "::dds_::" +
         std::string(n.substr(b + 1)) + "_";
}

namespace {

// The resource names an IDL text includes, in order.
std::vector<std::string> includes_of(std::string_view text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while ((pos = text.find("#include \"", pos)) != std::string_view::npos) {
    pos += 10;
    const auto end = text.find('"', pos);
    if (end == std::string_view::npos) break;
    std::string inc(text.substr(pos, end - pos));
    if (inc.size() > 4 && inc.ends_with(".idl")) out.push_back(inc.substr(0, inc.size() - 4));
    pos = end;
  }
  return out;
}

void collect(const std::string& name, std::set<std::string>& seen, std::vector<std::string>& order) {
  if (!seen.insert(name).second) return;
  order.push_back(name);
  for (const auto& inc : includes_of(levyswarm_idl_text(name + ".idl"))) collect(inc, seen, order);
}

// The type of the first member of the (last) struct in the text.
std::string first_member_type(std::string_view text) {
  const auto s = text.rfind("struct ");
  if (s == std::string_view::npos) return {};
  auto p = text.find('{', s);
  if (p == std::string_view::npos) return {};
  ++p;
  while (p < text.size()) {
    while (p < text.size() && (text[p] == ' ' || text[p] == '\n' || text[p] == '\t')) ++p;
    if (text.substr(p, 2) == "//") {  // a comment line
      p = text.find('\n', p);
      if (p == std::string_view::npos) return {};
      continue;
    }
    break;
  }
  const auto e = text.find_first_of(" \t", p);
  return std::string(text.substr(p, e - p));
}

}  // namespace

std::optional<RosSchema> ros2idl_schema(std::string_view ros_name) {
  const std::string name(ros_name);
  const std::string_view own = levyswarm_idl_text(name + ".idl");
  if (own.empty()) return std::nullopt;
  std::set<std::string> seen;
  std::vector<std::string> order;
  collect(name, seen, order);
  RosSchema s;
  s.name = name;
  s.encoding = "ros2idl";
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (i > 0) s.data += std::string(80, '=') + "\nIDL: " + order[i] + "\n";
    s.data += levyswarm_idl_text(order[i] + ".idl");
  }
  const std::string first = first_member_type(own);
  s.starts_with_stamp = first == "std_msgs::msg::Header" || first == "builtin_interfaces::msg::Time";
  return s;
}

std::optional<int64_t> leading_stamp_ns(std::string_view cdr) {
  if (cdr.size() < 12) return std::nullopt;
  const bool little = static_cast<unsigned char>(cdr[1]) & 1u;  // CDR_LE = 0x0001, PL_CDR_LE = 0x0003
  auto u32 = [&](std::size_t at) {
    uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      const auto byte = static_cast<uint32_t>(static_cast<unsigned char>(cdr[at + i]));
      v |= little ? byte << (8 * i) : byte << (8 * (3 - i));
    }
    return v;
  };
  const auto sec = static_cast<int32_t>(u32(4));
  const uint32_t nsec = u32(8);
  if (sec < 0 || nsec >= 1000000000u) return std::nullopt;
  return static_cast<int64_t>(sec) * 1000000000 + nsec;
}

}  // namespace levyswarm::record
