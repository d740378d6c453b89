#pragma once
// The Foxglove WebSocket protocol (foxglove/ws-protocol docs/spec.md), the server's side, with no
// socket in it: the subprotocol choice, the JSON ops a server sends, the binary frames, and one
// client's session (its subscriptions, and the status message that answers a bad request).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace levyswarm::view::foxglove {

/// ws-protocol's name, and the Foxglove SDK's (same messages; the SDK's server takes only it).
inline constexpr std::string_view kSubprotocolV1 = "foxglove.websocket.v1";
inline constexpr std::string_view kSubprotocolSdk = "foxglove.sdk.v1";

/// A client text message longer than this, in bytes, is refused with a status (the largest
/// legitimate one, a subscribe to every channel, is a few kB).
inline constexpr std::size_t kMaxClientMessageBytes = 64 * 1024;

/// The first subprotocol of the client's offer that this server speaks; nullopt if none.
std::optional<std::string> choose_subprotocol(const std::vector<std::string>& offered);

/// One channel as advertised.
struct Channel {
  uint32_t id = 0;
  std::string topic;            ///< e.g. "/swarm/ground_truth"
  std::string encoding;         ///< "cdr" or "json"
  std::string schema_name;      ///< e.g. "levyswarm_msgs/msg/GroundTruth", "foxglove.SceneUpdate"
  std::string schema;           ///< the schema's text (IDL, JSON schema); may be empty
  std::string schema_encoding;  ///< "ros2idl", "jsonschema"
};

enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

/// {"op":"serverInfo"}: capabilities "time" when the server publishes a clock.
std::string server_info_json(std::string_view name, std::string_view session_id, bool time,
                             const std::map<std::string, std::string>& metadata);
std::string advertise_json(const std::vector<Channel>& channels);
std::string status_json(StatusLevel level, std::string_view message);

/// Binary Message Data: opcode 0x01, u32 subscription id, u64 time (ns), payload; little-endian.
std::string message_data_frame(uint32_t subscription_id, uint64_t time_ns, std::string_view payload);
/// Binary Time: opcode 0x02, u64 time (ns).
std::string time_frame(uint64_t time_ns);

/// One client's subscriptions, fed with what the client sends. Never throws on bad input: a
/// request that cannot be honoured gives a status message to send back, and changes nothing.
class ClientSession {
 public:
  /// A text message. known(channel_id): the channel is advertised. Returns the status
  /// messages to send back (none if all went well).
  std::vector<std::string> on_text(std::string_view text, const std::function<bool(uint32_t)>& known);
  /// A binary message: nothing binary is accepted (no clientPublish, services or assets).
  std::vector<std::string> on_binary(std::string_view bytes);

  /// The subscription id of channel c, if subscribed.
  std::optional<uint32_t> subscription_of(uint32_t channel_id) const;
  std::size_t subscriptions() const { return by_channel_.size(); }

 private:
  std::map<uint32_t, uint32_t> by_channel_;       // channel id -> subscription id
  std::map<uint32_t, uint32_t> by_subscription_;  // subscription id -> channel id
};

}  // namespace levyswarm::view::foxglove
