#include "levyswarm/process/process_flags.h"

#include <csignal>
#include <cstdio>
#include <set>
#include <stdexcept>

#include <CLI/CLI.hpp>

namespace levyswarm::process {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }
}  // namespace

void add_override_flags(CLI::App& app, config::RunOverrides& o) {
  app.add_option("--seed", o.seed, "trial seed (overrides the file)");
  app.add_option("--robots", o.robots, "number of robots")->check(CLI::Range(1, 100000));
  app.add_option("--targets", o.targets, "number of targets")->check(CLI::Range(0, 100000));
  const auto names = agents::strategy_names();
  std::string list;
  for (auto n : names) list += (list.empty() ? "" : " | ") + std::string(n);
  app.add_option("--strategy", o.strategy, list)
      ->check(CLI::IsMember(std::vector<std::string>(names.begin(), names.end())));
  app.add_option("--max-time", o.max_time_s, "time limit, in simulated seconds")
      ->check(CLI::PositiveNumber);
  app.add_option("--control-period", o.control_period_steps,
                 "physics steps per control step (sensors and commands)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--brain", o.brain,
                 "python:FILE.py:CLASS: every robot's brain is that Python class instead of the "
                 "paper's controller (docs/python.md)");
  app.add_option("--set", o.sets,
                 "KEY=VALUE: set a scenario key (dotted path, e.g. controller.potential_field.k_rep=2; "
                 "VALUE is YAML: 2, cms, [1, 2], {a: 1}) before the file is read; repeatable")
      ->allow_extra_args(false)  // one KEY=VALUE per --set: a scenario after it stays positional
      ->take_all();
}

void add_bus_flags(CLI::App& app, bus::BusOptions& o) {
  app.add_option("--domain", o.domain, "DDS domain id (0-232); one per run keeps runs apart")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--discovery-server", o.discovery_server,
                 "HOST:PORT of a Fast DDS Discovery Server (default: $ROS_DISCOVERY_SERVER, "
                 "else multicast discovery)");
  app.add_option("--dds-profiles", o.profiles_file,
                 "Fast DDS XML profiles (default: $LEVYSWARM_DDS_PROFILES, else config/dds_profiles.xml)");
  app.add_option("--dds-participant-profile", o.participant_profile,
                 "participant profile in that file: levyswarm (UDP, the default), "
                 "levyswarm_udp (the same, UDP only) or levyswarm_shm (shared memory + UDP)")
      ->capture_default_str();
  app.add_option("--security", o.security_dir,
                 "DDS-Security keystore (levyswarm keys init); this process uses its enclave "
                 "DIR/enclaves/<name> (default: $LEVYSWARM_SECURITY, else no security)");
}

std::vector<std::string> bus_args(const bus::BusOptions& o) {
  std::vector<std::string> a = {"--domain", std::to_string(o.domain)};
  if (!o.discovery_server.empty()) a.insert(a.end(), {"--discovery-server", o.discovery_server});
  if (!o.profiles_file.empty()) a.insert(a.end(), {"--dds-profiles", o.profiles_file});
  a.insert(a.end(), {"--dds-participant-profile", o.participant_profile});
  if (!o.security_dir.empty()) a.insert(a.end(), {"--security", o.security_dir});
  return a;
}

const std::atomic<bool>& install_stop_signals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  std::signal(SIGPIPE, SIG_IGN);
  return g_stop;
}

std::vector<int32_t> parse_id_list(const std::string& text) {
  std::set<int32_t> ids;
  auto bad = [&] {
    return std::invalid_argument("robot ids '" + text + "': expected e.g. 3, 0-49 or 0-4,7");
  };
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = text.find(',', pos);
    const std::string part = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    if (part.empty()) throw bad();
    const std::size_t dash = part.find('-');
    try {
      std::size_t used = 0;
      if (dash == std::string::npos) {
        const int v = std::stoi(part, &used);
        if (used != part.size() || v < 0) throw bad();
        ids.insert(v);
      } else {
        const int lo = std::stoi(part.substr(0, dash), &used);
        if (used != dash) throw bad();
        const std::string hi_text = part.substr(dash + 1);
        const int hi = std::stoi(hi_text, &used);
        if (used != hi_text.size() || lo < 0 || hi < lo || hi - lo > 100000) throw bad();
        for (int v = lo; v <= hi; ++v) ids.insert(v);
      }
    } catch (const std::invalid_argument&) {
      throw bad();
    } catch (const std::out_of_range&) {
      throw bad();
    }
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return {ids.begin(), ids.end()};
}

}  // namespace levyswarm::process
