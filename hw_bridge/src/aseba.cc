#include "levyswarm/hw_bridge/aseba.h"

namespace levyswarm::hw_bridge::aseba {

namespace {

void put16(std::vector<uint8_t>& out, uint16_t v) {
  out.push_back(static_cast<uint8_t>(v & 0xFF));
  out.push_back(static_cast<uint8_t>(v >> 8));
}

uint16_t get16(const std::vector<uint8_t>& b, std::size_t at) {
  return static_cast<uint16_t>(b[at] | (b[at + 1] << 8));
}

// A uint8-length string at b[at]; false if it runs past the end.
bool get_string(const std::vector<uint8_t>& b, std::size_t& at, std::string& out) {
  if (at >= b.size()) return false;
  const std::size_t n = b[at];
  if (at + 1 + n > b.size()) return false;
  out.assign(b.begin() + static_cast<std::ptrdiff_t>(at + 1), b.begin() + static_cast<std::ptrdiff_t>(at + 1 + n));
  at += 1 + n;
  return true;
}

}  // namespace

std::vector<uint8_t> encode(uint16_t source, uint16_t type, const std::vector<uint16_t>& words) {
  std::vector<uint8_t> out;
  out.reserve(6 + 2 * words.size());
  put16(out, static_cast<uint16_t>(2 * words.size()));
  put16(out, source);
  put16(out, type);
  for (uint16_t w : words) put16(out, w);
  return out;
}

std::vector<uint8_t> list_nodes() { return encode(kBridgeSource, kListNodes, {kProtocolVersion}); }

std::vector<uint8_t> get_node_description(uint16_t node) {
  return encode(kBridgeSource, kGetNodeDescription, {node, kProtocolVersion});
}

std::vector<uint8_t> get_variables(uint16_t node, uint16_t start, uint16_t length) {
  return encode(kBridgeSource, kGetVariables, {node, start, length});
}

std::vector<uint8_t> set_variables(uint16_t node, uint16_t start, const std::vector<int16_t>& values) {
  std::vector<uint16_t> words{node, start};
  for (int16_t v : values) words.push_back(static_cast<uint16_t>(v));
  return encode(kBridgeSource, kSetVariables, words);
}

std::vector<uint8_t> set_bytecode(uint16_t node, uint16_t start, const std::vector<uint16_t>& words) {
  std::vector<uint16_t> payload{node, start};
  payload.insert(payload.end(), words.begin(), words.end());
  return encode(kBridgeSource, kSetBytecode, payload);
}

std::vector<uint8_t> reset(uint16_t node) { return encode(kBridgeSource, kReset, {node}); }
std::vector<uint8_t> run(uint16_t node) { return encode(kBridgeSource, kRun, {node}); }

std::optional<uint16_t> NodeDescription::local_event_id(const std::string& event) const {
  for (std::size_t i = 0; i < local_events.size(); ++i)
    if (local_events[i] == event) return static_cast<uint16_t>(0xFFFE - i);
  return std::nullopt;
}

void Splitter::feed(const uint8_t* data, std::size_t n) { buffer_.insert(buffer_.end(), data, data + n); }

std::optional<Message> Splitter::next() {
  if (buffer_.size() < 6) return std::nullopt;
  const std::size_t len = get16(buffer_, 0);
  if (buffer_.size() < 6 + len) return std::nullopt;
  Message m;
  m.source = get16(buffer_, 2);
  m.type = get16(buffer_, 4);
  m.payload.assign(buffer_.begin() + 6, buffer_.begin() + 6 + static_cast<std::ptrdiff_t>(len));
  buffer_.erase(buffer_.begin(), buffer_.begin() + 6 + static_cast<std::ptrdiff_t>(len));
  return m;
}

bool add_to_description(const Message& m, NodeDescription& d, uint16_t& next_offset) {
  const auto& p = m.payload;
  if (m.type == kDescription) {
    std::size_t at = 0;
    if (!get_string(p, at, d.name) || at + 14 > p.size()) return false;
    d.protocol_version = get16(p, at);
    d.bytecode_size = get16(p, at + 2);
    d.stack_size = get16(p, at + 4);
    d.variables_size = get16(p, at + 6);
    d.named_variable_count = get16(p, at + 8);
    d.local_event_count = get16(p, at + 10);
    d.variables.clear();
    d.local_events.clear();
    d.free_variable_index = 0;
    next_offset = 0;
    return true;
  }
  if (m.type == kNamedVariableDescription) {
    if (p.size() < 3) return false;
    const uint16_t size = get16(p, 0);
    std::size_t at = 2;
    std::string name;
    if (!get_string(p, at, name)) return false;
    // Aseba lays the named variables out one after another, in the order it describes them.
    d.variables[name] = {next_offset, size};
    next_offset = static_cast<uint16_t>(next_offset + size);
    d.free_variable_index = next_offset;
    return true;
  }
  if (m.type == kLocalEventDescription) {
    std::size_t at = 0;
    std::string name;
    if (!get_string(p, at, name)) return false;  // a description string follows; not needed
    d.local_events.push_back(name);
    return true;
  }
  return false;
}

bool parse_variables(const Message& m, uint16_t& start, std::vector<int16_t>& values) {
  if (m.type != kVariables || m.payload.size() < 2 || m.payload.size() % 2 != 0) return false;
  start = get16(m.payload, 0);
  values.clear();
  for (std::size_t at = 2; at < m.payload.size(); at += 2)
    values.push_back(static_cast<int16_t>(get16(m.payload, at)));
  return true;
}

}  // namespace levyswarm::hw_bridge::aseba
