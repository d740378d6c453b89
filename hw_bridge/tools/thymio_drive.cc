// levyswarm-thymio-drive: drives one Thymio through the bridge's own driver (failsafe program,
// calibration, stop read back) with a constant (v, omega) for a while, without a bus: for
// calibrating a robot against a tape measure, and for the playground calibration test.

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "bridge_config.h"
#include "levyswarm/hw_bridge/thymio.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  using namespace levyswarm;
  CLI::App app{"levyswarm-thymio-drive: a constant command to one Thymio for a while, then a stop"};
  std::string file, address;
  double v = 0, w = 0, seconds = 3.0;
  app.add_option("bridge", file, "bridge file, e.g. config/bridges/thymio.yaml")->required()->check(CLI::ExistingFile);
  app.add_option("--address", address, "the robot's HOST:PORT (overrides the file)");
  app.add_option("--linear", v, "forward speed, m/s")->capture_default_str();
  app.add_option("--angular", w, "yaw rate, rad/s, counter-clockwise")->capture_default_str();
  app.add_option("--seconds", seconds, "how long")->check(CLI::Range(0.0, 600.0))->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    auto cfg = bridge_node::load_bridge_config(file);
    if (cfg.driver != "thymio") throw std::runtime_error(file + ": driver is not thymio");
    if (!address.empty()) bridge_node::split_host_port(address, cfg.thymio.host, cfg.thymio.port);
    hw_bridge::ThymioDriver driver(cfg.thymio);
    if (!driver.connect(cfg.connect_timeout_s)) throw std::runtime_error("connect: " + driver.last_error());
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg.loop.period_s()));
    auto next = t0;
    hw_bridge::SensorFrame reading;
    std::printf("{\"started_s\":%.6f}\n", std::chrono::duration<double>(t0.time_since_epoch()).count());
    std::fflush(stdout);
    while (!g_stop && Clock::now() - t0 < std::chrono::duration<double>(seconds)) {
      if (!driver.write({v, w, 0})) throw std::runtime_error("write: " + driver.last_error());
      driver.read(reading, 0.8 * cfg.loop.period_s());  // as the bridge does; a late one is no loss
      next += period;
      std::this_thread::sleep_until(next);
    }
    const bool confirmed = driver.stop();
    driver.disconnect();
    std::printf("{\"stopped_s\":%.6f,\"confirmed\":%s}\n",
                std::chrono::duration<double>(Clock::now().time_since_epoch()).count(), confirmed ? "true" : "false");
    return confirmed ? EXIT_SUCCESS : EXIT_FAILURE;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "levyswarm-thymio-drive: %s\n", e.what());
    return EXIT_FAILURE;
  }
}
