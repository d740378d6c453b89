// Fuzz target: what a Foxglove client sends. The first byte picks text or binary, the rest is the
// message; ClientSession must never crash, must answer every refused request with one status
// message that is valid JSON, and must hold a subscription only on an advertised channel.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include <nlohmann/json.hpp>

#include "levyswarm/view/foxglove_protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  namespace fg = levyswarm::view::foxglove;
  static fg::ClientSession session;  // kept across inputs: state from earlier requests is fuzzed too
  const std::string_view body(reinterpret_cast<const char*>(data) + 1, size - 1);
  const auto known = [](uint32_t c) { return c >= 1 && c <= 8; };
  const auto out = (data[0] & 1) ? session.on_binary(body) : session.on_text(body, known);
  for (const auto& s : out) {
    const auto j = nlohmann::json::parse(s, nullptr, false);
    if (j.is_discarded() || j.value("op", "") != "status" || j.value("level", -1) != 2) std::abort();
  }
  for (uint32_t c = 0; c < 16; ++c)
    if (session.subscription_of(c) && !known(c)) std::abort();
  return 0;
}
