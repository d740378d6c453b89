#include "levyswarm/view/foxglove_protocol.h"

#include <nlohmann/json.hpp>

namespace levyswarm::view::foxglove {

namespace {

void put_le(std::string& out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

// A JSON number that is a whole, non-negative 32-bit value (ids are u32 on the wire).
std::optional<uint32_t> u32_of(const nlohmann::json& j) {
  if (j.is_number_unsigned()) {
    const auto v = j.get<uint64_t>();
    if (v <= 0xffffffffu) return static_cast<uint32_t>(v);
  } else if (j.is_number_integer()) {
    const auto v = j.get<int64_t>();
    if (v >= 0 && v <= 0xffffffffll) return static_cast<uint32_t>(v);
  }
  return std::nullopt;
}

std::string error(std::string_view message) { return status_json(StatusLevel::kError, message); }

}  // namespace

std::optional<std::string> choose_subprotocol(const std::vector<std::string>& offered) {
  for (const auto& p : offered)
    if (p == kSubprotocolV1 || p == kSubprotocolSdk) return p;
  return std::nullopt;
}

std::string server_info_json(std::string_view name, std::string_view session_id, bool time,
                             const std::map<std::string, std::string>& metadata) {
  nlohmann::json j = {{"op", "serverInfo"},
                      {"name", name},
                      {"capabilities", nlohmann::json::array()},
                      {"supportedEncodings", nlohmann::json::array()},
                      {"metadata", metadata},
                      {"sessionId", session_id}};
  if (time) j["capabilities"].push_back("time");
  return j.dump();
}

std::string advertise_json(const std::vector<Channel>& channels) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  return nlohmann::json{{"op", "advertise"}, {"channels", std::move(list)}}.dump();
}

std::string status_json(StatusLevel level, std::string_view message) {
  // dump() replaces bytes that are not UTF-8 (a client's garbage quoted back) instead of throwing.
  return nlohmann::json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
      -1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string message_data_frame(uint32_t subscription_id, uint64_t time_ns, std::string_view payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back(0x01);
  put_le(out, subscription_id, 4);
  put_le(out, time_ns, 8);
  out.append(payload);
  return out;
}

std::string time_frame(uint64_t time_ns) {
  std::string out;
  out.push_back(0x02);
  put_le(out, time_ns, 8);
  return out;
}

std::vector<std::string> ClientSession::on_binary(std::string_view bytes) {
  const int op = bytes.empty() ? -1 : static_cast<unsigned char>(bytes[0]);
  return {error("binary client message (opcode " + std::to_string(op) +
                ") refused: this server does not take client publishing, service calls or assets")};
}

std::vector<std::string> ClientSession::on_text(std::string_view text,
                                                const std::function<bool(uint32_t)>& known) {
  if (text.size() > kMaxClientMessageBytes)
    return {error("message of " + std::to_string(text.size()) + " bytes refused: at most " +
                  std::to_string(kMaxClientMessageBytes) + " bytes")};
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return {error("message refused: not a JSON object")};
  const auto op = j.find("op");
  if (op == j.end() || !op->is_string()) return {error("message refused: no string field 'op'")};
  const std::string name = op->get<std::string>();
  std::vector<std::string> out;
  if (name == "subscribe") {
    const auto subs = j.find("subscriptions");
    if (subs == j.end() || !subs->is_array()) return {error("subscribe refused: no array 'subscriptions'")};
    for (const auto& s : *subs) {
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId")) {
        out.push_back(error("subscription refused: it needs 'id' and 'channelId'"));
        continue;
      }
      const auto id = u32_of(s["id"]);
      const auto channel = u32_of(s["channelId"]);
      if (!id || !channel) {
        out.push_back(error("subscription refused: 'id' and 'channelId' are unsigned 32-bit numbers"));
      } else if (!known(*channel)) {
        out.push_back(error("subscription " + std::to_string(*id) + " refused: no channel " +
                            std::to_string(*channel)));
      } else if (by_subscription_.count(*id)) {
        out.push_back(error("subscription " + std::to_string(*id) + " refused: that id is in use"));
      } else if (by_channel_.count(*channel)) {
        out.push_back(error("subscription " + std::to_string(*id) + " refused: channel " +
                            std::to_string(*channel) + " is subscribed already"));
      } else {
        by_subscription_[*id] = *channel;
        by_channel_[*channel] = *id;
      }
    }
  } else if (name == "unsubscribe") {
    const auto ids = j.find("subscriptionIds");
    if (ids == j.end() || !ids->is_array()) return {error("unsubscribe refused: no array 'subscriptionIds'")};
    for (const auto& v : *ids) {
      const auto id = u32_of(v);
      const auto it = id ? by_subscription_.find(*id) : by_subscription_.end();
      if (it == by_subscription_.end()) {
        out.push_back(error("unsubscribe: no subscription " + (id ? std::to_string(*id) : v.dump())));
        continue;
      }
      by_channel_.erase(it->second);
      by_subscription_.erase(it);
    }
  } else {
    out.push_back(error("operation '" + name + "' is not supported by this server"));
  }
  return out;
}

std::optional<uint32_t> ClientSession::subscription_of(uint32_t channel_id) const {
  const auto it = by_channel_.find(channel_id);
  if (it == by_channel_.end()) return std::nullopt;
  return it->second;
}

}  // namespace levyswarm::view::foxglove
