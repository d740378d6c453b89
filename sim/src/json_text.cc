#include "levyswarm/sim/json_text.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <system_error>

namespace levyswarm::sim {

std::string number_text(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc()) std::abort();  // 64 characters hold every double
  return std::string(buf, end);
}

double time_as_written(double s) {
  // Beyond 2^53 ns (104 days) the product is no longer exact: leave such a time as it is.
  if (!std::isfinite(s) || std::fabs(s) > 9.0e6) return s;
  return std::round(s * 1e9) / 1e9;
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  // The shortest digits d1 d2 ... dk and the exponent: v = d1.d2...dk x 10^e.
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  if (ec != std::errc()) std::abort();
  const std::string sci(buf, end);
  const std::size_t e_at = sci.find('e');
  std::string digits;
  for (std::size_t i = 0; i < e_at; ++i)
    if (sci[i] >= '0' && sci[i] <= '9') digits += sci[i];
  const int exponent = std::atoi(sci.c_str() + e_at + 1);
  const int k = static_cast<int>(digits.size());
  const int n = exponent + 1;  // the decimal point's place after the first n digits
  std::string out = std::signbit(v) ? "-" : "";
  // nlohmann's format_buffer (min_exp -4, max_exp 15), so that only the digits can differ.
  if (k <= n && n <= 15) {
    out += digits + std::string(static_cast<std::size_t>(n - k), '0') + ".0";
  } else if (0 < n && n <= 15) {
    out += digits.substr(0, static_cast<std::size_t>(n)) + "." + digits.substr(static_cast<std::size_t>(n));
  } else if (-4 < n && n <= 0) {
    out += "0." + std::string(static_cast<std::size_t>(-n), '0') + digits;
  } else {
    out += digits.substr(0, 1);
    if (k > 1) out += "." + digits.substr(1);
    const int e = n - 1;
    out += e < 0 ? "e-" : "e+";
    const int a = std::abs(e);
    out += (a < 10 ? "0" : "") + std::to_string(a);
  }
  return out;
}

namespace {

template <class Json>
void write(const Json& j, int indent, int depth, std::string& out) {
  const bool pretty = indent >= 0;
  const auto newline = [&](int d) {
    if (pretty) out += "\n" + std::string(static_cast<std::size_t>(indent * d), ' ');
  };
  if (j.is_object()) {
    if (j.empty()) {
      out += "{}";
      return;
    }
    out += "{";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) out += ",";
      first = false;
      newline(depth + 1);
      out += Json(it.key()).dump();
      out += pretty ? ": " : ":";
      write(it.value(), indent, depth + 1, out);
    }
    newline(depth);
    out += "}";
  } else if (j.is_array()) {
    if (j.empty()) {
      out += "[]";
      return;
    }
    out += "[";
    bool first = true;
    for (const auto& e : j) {
      if (!first) out += ",";
      first = false;
      newline(depth + 1);
      write(e, indent, depth + 1, out);
    }
    newline(depth);
    out += "]";
  } else if (j.is_number_float()) {
    out += json_number(j.template get<double>());
  } else {
    out += j.dump();  // strings, integers, true/false, null: as nlohmann writes them
  }
}

}  // namespace

std::string json_text(const nlohmann::json& j, int indent) {
  std::string out;
  write(j, indent, 0, out);
  return out;
}

std::string json_text(const nlohmann::ordered_json& j, int indent) {
  std::string out;
  write(j, indent, 0, out);
  return out;
}

}  // namespace levyswarm::sim
