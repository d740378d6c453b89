#pragma once
// The few Aseba messages a Thymio II driver needs, as bytes (Aseba protocol version 5, as in
// Debian's aseba headers common/consts.h and common/msg/msg.h): a frame is uint16 payload length,
// uint16 source node, uint16 type, then the payload in little-endian 16-bit words; strings are a
// uint8 length and the bytes. Pure: no sockets here.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace levyswarm::hw_bridge::aseba {

inline constexpr uint16_t kProtocolVersion = 5;
inline constexpr uint16_t kDescription = 0x9000;
inline constexpr uint16_t kNamedVariableDescription = 0x9001;
inline constexpr uint16_t kLocalEventDescription = 0x9002;
inline constexpr uint16_t kVariables = 0x9005;
inline constexpr uint16_t kNodePresent = 0x900C;
inline constexpr uint16_t kSetBytecode = 0xA001;
inline constexpr uint16_t kReset = 0xA002;
inline constexpr uint16_t kRun = 0xA003;
inline constexpr uint16_t kGetVariables = 0xA00B;
inline constexpr uint16_t kSetVariables = 0xA00C;
inline constexpr uint16_t kGetNodeDescription = 0xA010;
inline constexpr uint16_t kListNodes = 0xA011;
/// Source id the bridge sends from (the "debug" destination, as Aseba Studio does).
inline constexpr uint16_t kBridgeSource = 0;

struct Message {
  uint16_t source = 0;
  uint16_t type = 0;
  std::vector<uint8_t> payload;
};

/// Frames a message (header + payload).
std::vector<uint8_t> encode(uint16_t source, uint16_t type, const std::vector<uint16_t>& words);
std::vector<uint8_t> list_nodes();
std::vector<uint8_t> get_node_description(uint16_t node);
std::vector<uint8_t> get_variables(uint16_t node, uint16_t start, uint16_t length);
std::vector<uint8_t> set_variables(uint16_t node, uint16_t start, const std::vector<int16_t>& values);
/// SET_BYTECODE of words at start (the node's bytecode memory), then RESET and RUN: how Aseba
/// Studio loads a program (RESET runs nothing; RUN starts the init code and the events).
std::vector<uint8_t> set_bytecode(uint16_t node, uint16_t start, const std::vector<uint16_t>& words);
std::vector<uint8_t> reset(uint16_t node);
std::vector<uint8_t> run(uint16_t node);

/// Splits a byte stream into messages; keeps a partial message for the next feed.
class Splitter {
 public:
  void feed(const uint8_t* data, std::size_t n);
  std::optional<Message> next();

 private:
  std::vector<uint8_t> buffer_;
};

/// A node's description as far as the driver needs it: name and named variables in order.
struct NodeDescription {
  std::string name;
  uint16_t protocol_version = 0;
  uint16_t bytecode_size = 0;    ///< words of bytecode memory
  uint16_t stack_size = 0;       ///< words of execution stack
  uint16_t variables_size = 0;   ///< words of variable memory
  uint16_t named_variable_count = 0;
  uint16_t local_event_count = 0;
  /// Offset (in words) and size of each named variable, from the sizes in description order.
  std::map<std::string, std::pair<uint16_t, uint16_t>> variables;
  /// First word after the named variables: where a program's own variables start.
  uint16_t free_variable_index = 0;
  /// Local events in description order; event i has id 0xFFFE - i (ASEBA_EVENT_LOCAL_EVENTS_START).
  std::vector<std::string> local_events;
  bool complete() const {
    return named_variable_count > 0 && variables.size() == named_variable_count &&
           local_events.size() == local_event_count;
  }
  /// The id of a local event by name, if the node has it.
  std::optional<uint16_t> local_event_id(const std::string& event) const;
};

/// Folds DESCRIPTION, NAMED_VARIABLE_DESCRIPTION and LOCAL_EVENT_DESCRIPTION messages into d; false if malformed.
bool add_to_description(const Message& m, NodeDescription& d, uint16_t& next_offset);

/// The values of a VARIABLES message; false if malformed.
bool parse_variables(const Message& m, uint16_t& start, std::vector<int16_t>& values);

}  // namespace levyswarm::hw_bridge::aseba
