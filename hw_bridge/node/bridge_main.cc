// levyswarm-bridge: a real robot's body on the bus (real-time mode).

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "bridge_config.h"
#include "bridge_node.h"
#include "levyswarm/hw_bridge/mavlink_driver.h"
#include "levyswarm/hw_bridge/thymio.h"
#include "levyswarm/process/command_line.h"
#include "levyswarm/process/process_flags.h"
#include "levyswarm/process/run_main.h"

int main(int argc, char** argv) {
  using namespace levyswarm;
  CLI::App app{"levyswarm-bridge: a real robot (Thymio II over Aseba, or a MAVLink vehicle) on the "
               "bus as robot_<id>: publishes its sensors at a fixed rate, obeys cmd_motion, and "
               "stops the motors when commands stop coming"};
  std::string file;
  int id = -1;
  std::string address;
  std::optional<double> rate, timeout;
  bool quiet = false;
  bridge_node::BridgeNodeOptions options;
  app.add_option("bridge", file, "bridge file, e.g. config/bridges/thymio.yaml")->required()->check(CLI::ExistingFile);
  app.add_option("--id", id, "the robot id on the bus (rt/robot_<id>/...)")->required()->check(CLI::NonNegativeNumber);
  app.add_option("--address", address,
                 "the robot's HOST:PORT (thymio: Aseba TCP; mavlink: UDP port to listen on), "
                 "overrides the file");
  app.add_option("--rate", rate, "sensor frames per second (overrides loop.rate_hz)")->check(CLI::Range(0.5, 1000.0));
  app.add_option("--command-timeout", timeout, "seconds without a command before the motors stop")
      ->check(CLI::Range(0.01, 60.0));
  process::add_bus_flags(app, options.bus);
  app.add_flag("-q,--quiet", quiet, "no log on stderr");
  bool allow_no_failsafe = false;
  app.add_flag("--allow-no-vehicle-failsafe", allow_no_failsafe,
               "mavlink: drive a vehicle even if none of its own failsafes would stop it when this "
               "bridge, its host or the link dies (DANGEROUS; warned about at every connect)");
  if (const auto code = process::parse_command_line(app, argc, argv, "levyswarm-bridge")) return *code;
  const auto& stop = process::install_stop_signals();
  const std::string who = "levyswarm-bridge[robot " + std::to_string(id) + "]";
  return process::run_main(who, [&]() -> int {
    bridge_node::BridgeConfig cfg = bridge_node::load_bridge_config(file);
    if (rate) cfg.loop.rate_hz = *rate;
    if (timeout) cfg.loop.command_timeout_s = *timeout;
    hw_bridge::validate(cfg.loop);
    std::unique_ptr<hw_bridge::Driver> driver;
    if (cfg.driver == "thymio") {
      if (!address.empty()) bridge_node::split_host_port(address, cfg.thymio.host, cfg.thymio.port);
      driver = std::make_unique<hw_bridge::ThymioDriver>(cfg.thymio);
    } else {
      if (!address.empty()) bridge_node::split_host_port(address, cfg.mavlink.listen_host, cfg.mavlink.listen_port);
      if (allow_no_failsafe) {
        cfg.mavlink.require_vehicle_failsafe = false;
        // Loudly, even with -q: this is the one way the vehicle may keep moving on its own.
        std::fprintf(stderr, "%s: WARNING: --allow-no-vehicle-failsafe: if this bridge, its host or the link "
                             "dies, a vehicle without a failsafe of its own keeps its last command\n", who.c_str());
      }
      driver = std::make_unique<hw_bridge::MavlinkDriver>(cfg.mavlink);
    }
    options.robot_id = id;
    if (!quiet) options.log = [&who](const std::string& line) { std::fprintf(stderr, "%s: %s\n", who.c_str(), line.c_str()); };
    const auto s = bridge_node::run_bridge(cfg, *driver, options, stop);
    if (!quiet)
      std::fprintf(stderr,
                   "%s: %llu frames, %llu commands (%llu rejected, %llu stale), %llu watchdog stops, "
                   "robot lost %llu times; sense to act (a frame's reading to its command's arrival): "
                   "median %.0f ms, p99 %.0f ms\n",
                   who.c_str(), static_cast<unsigned long long>(s.loop.frames),
                   static_cast<unsigned long long>(s.loop.commands), static_cast<unsigned long long>(s.loop.rejected),
                   static_cast<unsigned long long>(s.loop.stale), static_cast<unsigned long long>(s.loop.watchdog_stops),
                   static_cast<unsigned long long>(s.robot_lost), s.loop.sense_to_act.quantile_ms(0.5),
                   s.loop.sense_to_act.quantile_ms(0.99));
    return bus::kExitOk;
  });
}
