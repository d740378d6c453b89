#include "levyswarm/hw_bridge/aseba_failsafe.h"

#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#ifdef LEVYSWARM_HAVE_ASEBA_COMPILER
#include <common/msg/TargetDescription.h>
#include <compiler/compiler.h>
#endif

namespace levyswarm::hw_bridge::aseba {
namespace {

// asebaplayground 1.6.99's Thymio II, as its description reads (variables in order, local events).
const std::vector<std::pair<std::string, uint16_t>> kPlaygroundVariables{
    {"_id", 1}, {"event.source", 1}, {"event.args", 32}, {"_productId", 1}, {"_fwversion", 2},
    {"button.backward", 1}, {"button.left", 1}, {"button.center", 1}, {"button.forward", 1},
    {"button.right", 1}, {"prox.horizontal", 7}, {"prox.comm.rx", 1}, {"prox.comm.tx", 1},
    {"prox.ground.ambiant", 2}, {"prox.ground.reflected", 2}, {"prox.ground.delta", 2},
    {"motor.left.target", 1}, {"motor.right.target", 1}, {"motor.left.speed", 1}, {"motor.right.speed", 1},
    {"motor.left.pwm", 1}, {"motor.right.pwm", 1}, {"acc", 3}, {"temperature", 1}, {"rc5.address", 1},
    {"rc5.command", 1}, {"mic.intensity", 1}, {"mic.threshold", 1}, {"timer.period", 2}, {"sd.present", 1}};
const std::vector<std::string> kPlaygroundEvents{
    "button.backward", "button.left", "button.center", "button.forward", "button.right", "buttons", "prox",
    "prox.comm", "tap", "acc", "mic", "sound.finished", "temperature", "rc5", "motor", "timer0", "timer1"};

// Another layout, shifted everywhere, so that nothing can match by accident.
const std::vector<std::pair<std::string, uint16_t>> kOtherVariables{
    {"pad", 300}, {"motor.right.target", 1}, {"timer.period", 2}, {"motor.left.target", 1}, {"pad.b", 20}};
const std::vector<std::string> kOtherEvents{"timer1", "timer0"};

NodeDescription describe(const std::vector<std::pair<std::string, uint16_t>>& vars,
                         const std::vector<std::string>& events, uint16_t variables_size = 586) {
  NodeDescription d;
  d.name = "thymio-II";
  d.protocol_version = 5;
  d.bytecode_size = 1534;
  d.stack_size = 32;
  d.variables_size = variables_size;
  d.named_variable_count = static_cast<uint16_t>(vars.size());
  d.local_event_count = static_cast<uint16_t>(events.size());
  uint16_t at = 0;
  for (const auto& [name, size] : vars) {
    d.variables[name] = {at, size};
    at = static_cast<uint16_t>(at + size);
  }
  d.free_variable_index = at;
  d.local_events = events;
  return d;
}

TEST(AsebaFailsafe, LayoutComesFromTheDescription) {
  std::string error;
  const auto l = failsafe_layout(describe(kPlaygroundVariables, kPlaygroundEvents), error);
  ASSERT_TRUE(l) << error;
  EXPECT_EQ(l->timer_event, 0xFFFE - 15);
  EXPECT_EQ(l->timer_period, 71);
  EXPECT_EQ(l->left_target, 57);
  EXPECT_EQ(l->right_target, 58);
  EXPECT_EQ(l->first_free, 74);
  EXPECT_EQ(l->fs_ticks(), 77);
}

TEST(AsebaFailsafe, ANodeWithoutWhatTheProgramNeedsIsRefusedByName) {
  std::string error;
  auto vars = kPlaygroundVariables;
  vars.pop_back();
  vars.erase(vars.end() - 1);  // timer.period
  EXPECT_FALSE(failsafe_layout(describe(vars, kPlaygroundEvents), error));
  EXPECT_NE(error.find("timer.period"), std::string::npos) << error;
  EXPECT_FALSE(failsafe_layout(describe(kPlaygroundVariables, {"timer1"}), error));
  EXPECT_NE(error.find("timer0"), std::string::npos) << error;
  EXPECT_FALSE(failsafe_layout(describe(kPlaygroundVariables, kPlaygroundEvents, 76), error));
  EXPECT_NE(error.find("no room"), std::string::npos) << error;
}

TEST(AsebaFailsafe, TtlStopsTheMotorsWithinTheHeartbeatTimeout) {
  // Zeroed at the (ttl + 1)-th tick after a refresh, the first within one tick: at most
  // (ttl + 1) * tick after it.
  EXPECT_EQ(failsafe_ttl_ticks(0.3, 50), 5);
  EXPECT_EQ(failsafe_ttl_ticks(0.32, 50), 5);
  EXPECT_EQ(failsafe_ttl_ticks(0.35, 50), 6);
  EXPECT_EQ(failsafe_ttl_ticks(0.1, 50), 1);
  EXPECT_EQ(failsafe_ttl_ticks(0.05, 50), 1);  // never 0: that would never drive
  for (double t : {0.1, 0.25, 0.3, 0.47, 1.0})
    EXPECT_LE((failsafe_ttl_ticks(t, 50) + 1) * 0.05, t + 1e-9) << t;
}

#ifdef LEVYSWARM_HAVE_ASEBA_COMPILER
// What Debian's Aseba compiler (libasebacompiler) makes of failsafe_source() for a description.
std::vector<uint16_t> compile_with_aseba(const NodeDescription& n, int tick_ms, unsigned& allocated) {
  Aseba::TargetDescription d;
  d.name = L"thymio-II";
  d.protocolVersion = n.protocol_version;
  d.bytecodeSize = n.bytecode_size;
  d.variablesSize = n.variables_size;
  d.stackSize = n.stack_size;
  // The description's order, which the map in NodeDescription lost: by offset.
  std::vector<std::pair<uint16_t, std::pair<std::string, uint16_t>>> by_offset;
  for (const auto& [name, at] : n.variables) by_offset.push_back({at.first, {name, at.second}});
  std::sort(by_offset.begin(), by_offset.end());
  for (const auto& [at, v] : by_offset) d.namedVariables.emplace_back(std::wstring(v.first.begin(), v.first.end()), v.second);
  for (const auto& e : n.local_events) {
    Aseba::TargetDescription::LocalEvent le;
    le.name = std::wstring(e.begin(), e.end());
    d.localEvents.push_back(le);
  }
  const std::string source = failsafe_source(tick_ms);
  std::wistringstream in(std::wstring(source.begin(), source.end()));
  Aseba::Compiler compiler;
  compiler.setTargetDescription(&d);
  Aseba::CommonDefinitions common;
  compiler.setCommonDefinitions(&common);
  Aseba::BytecodeVector bytecode;
  Aseba::Error error;
  EXPECT_TRUE(compiler.compile(in, bytecode, allocated, error)) << std::string(error.toWString().begin(), error.toWString().end());
  std::vector<uint16_t> out;
  for (const auto& e : bytecode) out.push_back(e.bytecode);
  return out;
}

TEST(AsebaFailsafe, OurBytecodeIsWhatDebiansAsebaCompilerMakesOfTheSource) {
  for (const auto& [vars, events] : {std::pair{kPlaygroundVariables, kPlaygroundEvents},
                                     std::pair{kOtherVariables, kOtherEvents}}) {
    const NodeDescription d = describe(vars, events);
    std::string error;
    const auto l = failsafe_layout(d, error);
    ASSERT_TRUE(l) << error;
    for (int tick : {50, 20, 1000}) {
      unsigned allocated = 0;
      const auto expected = compile_with_aseba(d, tick, allocated);
      EXPECT_EQ(failsafe_bytecode(*l, tick), expected) << "tick " << tick << " ms, first free " << l->first_free;
      // The compiler put the program's variables where the layout says.
      EXPECT_EQ(allocated, l->first_free + kFailsafeVariables);
    }
  }
}
#endif

}  // namespace
}  // namespace levyswarm::hw_bridge::aseba
