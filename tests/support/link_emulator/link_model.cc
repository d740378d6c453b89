#include "link_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace levyswarm::link {

namespace {

double number(const std::string& key, const std::string& value, double lo, double hi) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || !std::isfinite(v) || v < lo || v > hi)
    throw std::invalid_argument(key + "=" + value + ": expected a number in [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  return v;
}

}  // namespace

Direction parse_direction(const std::string& text) {
  Direction d;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("'" + item + "': expected KEY=VALUE");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "delay") d.delay_ms = number(key, value, 0.0, 10000.0);
    else if (key == "jitter") d.jitter_ms = number(key, value, 0.0, 10000.0);
    else if (key == "loss") d.loss = number(key, value, 0.0, 1.0);
    else if (key == "reorder") d.reorder = number(key, value, 0.0, 1.0);
    else if (key == "rate") d.rate_kbit = number(key, value, 0.0, 1e8);
    else if (key == "dist") {
      if (value == "uniform") d.jitter = Jitter::kUniform;
      else if (value == "normal") d.jitter = Jitter::kNormal;
      else throw std::invalid_argument("dist=" + value + ": expected uniform or normal");
    } else {
      throw std::invalid_argument("unknown key '" + key + "' (delay, jitter, dist, loss, reorder, rate)");
    }
  }
  return d;
}

LinkModel::LinkModel(const Direction& d, uint64_t seed) : d_(d), rng_(seed) {}

std::optional<int64_t> LinkModel::release_at(int64_t now_ns, std::size_t bytes) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Every packet draws the same numbers whatever its fate, so one setting changes no other's.
  const double lost = unit(rng_), skip = unit(rng_);
  double u = 0.0;
  if (d_.jitter == Jitter::kUniform) u = (2.0 * unit(rng_) - 1.0) * d_.jitter_ms;
  else u = std::normal_distribution<double>(0.0, 1.0)(rng_) * d_.jitter_ms;
  if (lost < d_.loss) return std::nullopt;
  const double wait_ms = skip < d_.reorder ? 0.0 : std::max(0.0, d_.delay_ms + u);
  int64_t at = now_ns + static_cast<int64_t>(std::llround(wait_ms * 1e6));
  if (d_.rate_kbit > 0.0) {
    const auto tx_ns = static_cast<int64_t>(std::llround(static_cast<double>(bytes) * 8.0 / (d_.rate_kbit * 1e3) * 1e9));
    at = std::max(at, link_free_ns_) + tx_ns;
    link_free_ns_ = at;
  }
  return at;
}

}  // namespace levyswarm::link
