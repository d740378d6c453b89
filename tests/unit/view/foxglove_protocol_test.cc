#include <cstring>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "levyswarm/view/foxglove_protocol.h"

namespace levyswarm::view::foxglove {
namespace {

uint64_t le(const std::string& s, std::size_t at, int bytes) {
  uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}

TEST(FoxgloveProtocol, ChoosesEitherSubprotocolAndNothingElse) {
  EXPECT_EQ(choose_subprotocol({"foxglove.websocket.v1"}), "foxglove.websocket.v1");
  EXPECT_EQ(choose_subprotocol({"foxglove.sdk.v1"}), "foxglove.sdk.v1");
  EXPECT_EQ(choose_subprotocol({"x", "foxglove.sdk.v1", "foxglove.websocket.v1"}), "foxglove.sdk.v1");
  EXPECT_FALSE(choose_subprotocol({"foxglove.websocket.v2", "ros"}));
  EXPECT_FALSE(choose_subprotocol({}));
}

TEST(FoxgloveProtocol, FramesAreLittleEndianWithTheirOpcodes) {
  const std::string m = message_data_frame(0x01020304u, 0x1122334455667788ull, "cdr!");
  ASSERT_EQ(m.size(), 1u + 4 + 8 + 4);
  EXPECT_EQ(m[0], 0x01);
  EXPECT_EQ(le(m, 1, 4), 0x01020304u);
  EXPECT_EQ(le(m, 5, 8), 0x1122334455667788ull);
  EXPECT_EQ(m.substr(13), "cdr!");
  const std::string t = time_frame(1344000000ull);
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(t[0], 0x02);
  EXPECT_EQ(le(t, 1, 8), 1344000000ull);
}

TEST(FoxgloveProtocol, ServerInfoAndAdvertiseCarryTheSpecsFields) {
  const auto info = nlohmann::json::parse(server_info_json("levyswarm", "s1", true, {{"domain", "7"}}));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["capabilities"], nlohmann::json::array({"time"}));
  EXPECT_EQ(info["metadata"]["domain"], "7");
  EXPECT_EQ(info["sessionId"], "s1");
  const auto adv = nlohmann::json::parse(
      advertise_json({{3, "/swarm/ground_truth", "cdr", "levyswarm_msgs/msg/GroundTruth", "struct X {};", "ros2idl"}}));
  EXPECT_EQ(adv["op"], "advertise");
  ASSERT_EQ(adv["channels"].size(), 1u);
  EXPECT_EQ(adv["channels"][0]["id"], 3);
  EXPECT_EQ(adv["channels"][0]["topic"], "/swarm/ground_truth");
  EXPECT_EQ(adv["channels"][0]["encoding"], "cdr");
  EXPECT_EQ(adv["channels"][0]["schemaName"], "levyswarm_msgs/msg/GroundTruth");
  EXPECT_EQ(adv["channels"][0]["schemaEncoding"], "ros2idl");
  const auto st = nlohmann::json::parse(status_json(StatusLevel::kWarning, "careful"));
  EXPECT_EQ(st["op"], "status");
  EXPECT_EQ(st["level"], 1);
  EXPECT_EQ(st["message"], "careful");
}

// The status's level and whether its message says what (a test can fail: each case is checked).
void expect_error(const std::vector<std::string>& out, const std::string& says) {
  ASSERT_EQ(out.size(), 1u) << says;
  const auto j = nlohmann::json::parse(out[0]);
  EXPECT_EQ(j["op"], "status");
  EXPECT_EQ(j["level"], 2);
  EXPECT_NE(j["message"].get<std::string>().find(says), std::string::npos) << j["message"];
}

TEST(FoxgloveSession, SubscribesAndUnsubscribesKnownChannels) {
  ClientSession dut;
  const std::set<uint32_t> known{1, 2, 5};
  const auto k = [&](uint32_t c) { return known.count(c) > 0; };
  EXPECT_TRUE(dut.on_text(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":1},{"id":7,"channelId":5}]})", k).empty());
  EXPECT_EQ(dut.subscription_of(1), 0u);
  EXPECT_EQ(dut.subscription_of(5), 7u);
  EXPECT_FALSE(dut.subscription_of(2));
  EXPECT_TRUE(dut.on_text(R"({"op":"unsubscribe","subscriptionIds":[0]})", k).empty());
  EXPECT_FALSE(dut.subscription_of(1));
  EXPECT_EQ(dut.subscriptions(), 1u);
}

TEST(FoxgloveSession, BadRequestsGetAStatusAndChangeNothing) {
  ClientSession dut;
  const auto k = [](uint32_t c) { return c == 1; };
  ASSERT_TRUE(dut.on_text(R"({"op":"subscribe","subscriptions":[{"id":4,"channelId":1}]})", k).empty());
  expect_error(dut.on_text(R"({"op":"subscribe","subscriptions":[{"id":5,"channelId":99}]})", k), "no channel 99");
  expect_error(dut.on_text(R"({"op":"subscribe","subscriptions":[{"id":4,"channelId":1}]})", k), "in use");
  expect_error(dut.on_text(R"({"op":"subscribe","subscriptions":[{"id":6,"channelId":1}]})", k), "subscribed already");
  expect_error(dut.on_text(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})", k), "unsigned 32-bit");
  expect_error(dut.on_text(R"({"op":"subscribe","subscriptions":[{"id":1}]})", k), "needs 'id' and 'channelId'");
  expect_error(dut.on_text(R"({"op":"subscribe"})", k), "no array 'subscriptions'");
  expect_error(dut.on_text(R"({"op":"unsubscribe","subscriptionIds":[9]})", k), "no subscription 9");
  expect_error(dut.on_text(R"({"op":"callService"})", k), "'callService' is not supported");
  expect_error(dut.on_text("{not json", k), "not a JSON object");
  expect_error(dut.on_text("[1,2]", k), "not a JSON object");
  expect_error(dut.on_text(R"({"op":7})", k), "no string field 'op'");
  expect_error(dut.on_text(std::string(kMaxClientMessageBytes + 1, ' '), k), "refused: at most");
  expect_error(dut.on_binary(std::string("\x01\0\0\0\0", 5)), "binary client message (opcode 1)");
  expect_error(dut.on_binary(""), "opcode -1");
  EXPECT_EQ(dut.subscriptions(), 1u);
  EXPECT_EQ(dut.subscription_of(1), 4u);
}

}  // namespace
}  // namespace levyswarm::view::foxglove
