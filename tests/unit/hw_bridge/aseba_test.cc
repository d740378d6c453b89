#include "levyswarm/hw_bridge/aseba.h"

#include <gtest/gtest.h>

namespace levyswarm::hw_bridge::aseba {
namespace {

std::vector<uint8_t> string_field(const std::string& s) {
  std::vector<uint8_t> out{static_cast<uint8_t>(s.size())};
  out.insert(out.end(), s.begin(), s.end());
  return out;
}

Message named_variable(uint16_t size, const std::string& name) {
  Message m{3, kNamedVariableDescription, {static_cast<uint8_t>(size & 0xFF), static_cast<uint8_t>(size >> 8)}};
  auto s = string_field(name);
  m.payload.insert(m.payload.end(), s.begin(), s.end());
  return m;
}

TEST(Aseba, FramesAreLengthSourceTypeThenLittleEndianWords) {
  const auto bytes = get_variables(3, 42, 7);
  const std::vector<uint8_t> expected{6, 0, 0, 0, 0x0B, 0xA0, 3, 0, 42, 0, 7, 0};
  EXPECT_EQ(bytes, expected);
  const auto set = set_variables(3, 57, {-1, 300});
  const std::vector<uint8_t> expected_set{8, 0, 0, 0, 0x0C, 0xA0, 3, 0, 57, 0, 0xFF, 0xFF, 0x2C, 0x01};
  EXPECT_EQ(set, expected_set);
}

TEST(Aseba, SplitterReassemblesMessagesAcrossFeeds) {
  auto a = encode(7, kVariables, {42, 1, 2});
  auto b = encode(7, kNodePresent, {5});
  std::vector<uint8_t> stream = a;
  stream.insert(stream.end(), b.begin(), b.end());
  Splitter dut;
  dut.feed(stream.data(), 5);
  EXPECT_FALSE(dut.next());
  dut.feed(stream.data() + 5, stream.size() - 5);
  auto m1 = dut.next();
  auto m2 = dut.next();
  ASSERT_TRUE(m1 && m2);
  EXPECT_EQ(m1->source, 7);
  EXPECT_EQ(m1->type, kVariables);
  uint16_t start = 0;
  std::vector<int16_t> values;
  ASSERT_TRUE(parse_variables(*m1, start, values));
  EXPECT_EQ(start, 42);
  EXPECT_EQ(values, (std::vector<int16_t>{1, 2}));
  EXPECT_EQ(m2->type, kNodePresent);
  EXPECT_FALSE(dut.next());
}

TEST(Aseba, OffsetsComeFromTheDescriptionInOrder) {
  Message d{3, kDescription, string_field("thymio-II")};
  for (int w : {5, 1534, 32, 586, 3, 2, 52}) {
    d.payload.push_back(static_cast<uint8_t>(w & 0xFF));
    d.payload.push_back(static_cast<uint8_t>(w >> 8));
  }
  NodeDescription dut;
  uint16_t next = 0;
  ASSERT_TRUE(add_to_description(d, dut, next));
  EXPECT_EQ(dut.name, "thymio-II");
  EXPECT_EQ(dut.protocol_version, 5);
  EXPECT_EQ(dut.named_variable_count, 3);
  ASSERT_TRUE(add_to_description(named_variable(2, "_id"), dut, next));
  ASSERT_TRUE(add_to_description(named_variable(7, "prox.horizontal"), dut, next));
  EXPECT_FALSE(dut.complete());
  ASSERT_TRUE(add_to_description(named_variable(1, "motor.left.target"), dut, next));
  EXPECT_FALSE(dut.complete());  // the local events are still to come
  EXPECT_EQ(dut.free_variable_index, 10);
  for (const char* e : {"timer1", "timer0"}) {
    Message m{3, kLocalEventDescription, string_field(e)};
    auto doc = string_field("a timer");
    m.payload.insert(m.payload.end(), doc.begin(), doc.end());
    ASSERT_TRUE(add_to_description(m, dut, next));
  }
  EXPECT_TRUE(dut.complete());
  EXPECT_EQ(dut.local_event_id("timer0"), 0xFFFE - 1);  // ASEBA_EVENT_LOCAL_EVENTS_START - index
  EXPECT_FALSE(dut.local_event_id("motor"));
  EXPECT_EQ(dut.bytecode_size, 1534);
  EXPECT_EQ(dut.variables.at("prox.horizontal"), (std::pair<uint16_t, uint16_t>{2, 7}));
  EXPECT_EQ(dut.variables.at("motor.left.target"), (std::pair<uint16_t, uint16_t>{9, 1}));
}

TEST(Aseba, MalformedMessagesAreRejected) {
  NodeDescription d;
  uint16_t next = 0;
  Message truncated{3, kDescription, {9, 't', 'h'}};  // string runs past the end
  EXPECT_FALSE(add_to_description(truncated, d, next));
  Message odd{3, kVariables, {42, 0, 1}};
  uint16_t start = 0;
  std::vector<int16_t> v;
  EXPECT_FALSE(parse_variables(odd, start, v));
}

}  // namespace
}  // namespace levyswarm::hw_bridge::aseba
