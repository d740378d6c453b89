#include "bridge_config.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "levyswarm/config/loader.h"

namespace levyswarm::bridge_node {
namespace {

std::string write_file(const std::string& text) {
  char name[] = "/tmp/levyswarm_bridge_config_XXXXXX";
  const int fd = mkstemp(name);
  if (fd >= 0) close(fd);
  std::ofstream(name) << text;
  return name;
}

TEST(BridgeConfig, TheShippedFilesLoad) {
  const auto t = load_bridge_config(LEVYSWARM_SOURCE_DIR "/config/bridges/thymio.yaml");
  EXPECT_EQ(t.driver, "thymio");
  EXPECT_EQ(t.thymio.prox_indices.size(), 7u);
  EXPECT_DOUBLE_EQ(t.loop.command_timeout_s, 0.35);
  EXPECT_DOUBLE_EQ(t.thymio.units_per_mps, 2500);  // the real Thymio II's
  const auto p = load_bridge_config(LEVYSWARM_SOURCE_DIR "/config/bridges/thymio-playground.yaml");
  EXPECT_GT(p.thymio.units_per_mps, t.thymio.units_per_mps);  // the playground's is slower
  EXPECT_DOUBLE_EQ(p.thymio.heartbeat_timeout_s, 0.3);
  const auto m = load_bridge_config(LEVYSWARM_SOURCE_DIR "/config/bridges/bluerov2.yaml");
  EXPECT_EQ(m.driver, "mavlink");
}

TEST(BridgeConfig, ReadsEveryField) {
  const auto f = write_file(
      "driver: thymio\nloop: {rate_hz: 20, command_timeout_s: 0.3}\n"
      "thymio: {address: '10.0.0.5:33334', node_id: 7, prox_indices: [0, 2, 4],\n"
      "         calibration: [[100, 0.1], [200, 0.05]], units_per_radps: 90,\n"
      "         failsafe_tick_ms: 20, heartbeat_timeout_s: 0.25}\n"
      "mavlink: {require_vehicle_failsafe: false, stop_ack_timeout_s: 0.5}\n");
  const auto c = load_bridge_config(f);
  std::remove(f.c_str());
  EXPECT_DOUBLE_EQ(c.loop.rate_hz, 20);
  EXPECT_DOUBLE_EQ(c.loop.command_timeout_s, 0.3);
  EXPECT_EQ(c.thymio.host, "10.0.0.5");
  EXPECT_EQ(c.thymio.port, 33334);
  EXPECT_EQ(c.thymio.node_id, 7);
  EXPECT_EQ(c.thymio.prox_indices, (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(c.thymio.calibration.size(), 2u);
  EXPECT_DOUBLE_EQ(c.thymio.units_per_radps, 90);
  EXPECT_EQ(c.thymio.failsafe_tick_ms, 20);
  EXPECT_DOUBLE_EQ(c.thymio.heartbeat_timeout_s, 0.25);
  EXPECT_FALSE(c.mavlink.require_vehicle_failsafe);
  EXPECT_DOUBLE_EQ(c.mavlink.stop_ack_timeout_s, 0.5);
}

TEST(BridgeConfig, BadInputNamesTheKey) {
  auto message = [](const std::string& text) {
    const auto f = write_file(text);
    std::string what;
    try {
      load_bridge_config(f);
    } catch (const config::ConfigError& e) {
      what = e.what();
    }
    std::remove(f.c_str());
    return what;
  };
  EXPECT_NE(message("driver: roomba\n").find("driver"), std::string::npos);
  EXPECT_NE(message("loop: {rate_hz: 0}\n").find("rate_hz"), std::string::npos);
  EXPECT_NE(message("loop: {rat_hz: 10}\n").find("rat_hz"), std::string::npos);
  EXPECT_NE(message("thymio: {calibration: [[200, 0.1], [100, 0.05]]}\n").find("increase"), std::string::npos);
  EXPECT_NE(message("thymio: {address: 'nowhere'}\n").find("HOST:PORT"), std::string::npos);
  // The old calibration keys are gone: a file that has them says so.
  EXPECT_NE(message("thymio: {mps_per_unit: 0.0004}\n").find("mps_per_unit"), std::string::npos);
  // A heartbeat shorter than a frame would stop the robot between two of the bridge's writes.
  EXPECT_NE(message("loop: {rate_hz: 2}\nthymio: {heartbeat_timeout_s: 0.3}\n").find("heartbeat_timeout_s"),
            std::string::npos);
  EXPECT_NE(message("thymio: {failsafe_tick_ms: 200, heartbeat_timeout_s: 0.3}\n").find("two failsafe ticks"),
            std::string::npos);
}

}  // namespace
}  // namespace levyswarm::bridge_node
