#include "levyswarm/process/process_flags.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace levyswarm::process {
namespace {

using config::resolve_run_config;
using config::RunOverrides;

TEST(ProcessFlags, ParsesIdLists) {
  EXPECT_EQ(parse_id_list("3"), (std::vector<int32_t>{3}));
  EXPECT_EQ(parse_id_list("0-4"), (std::vector<int32_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(parse_id_list("7,0-2,2"), (std::vector<int32_t>{0, 1, 2, 7}));
  for (const char* bad : {"", "a", "3-", "-3", "5-2", "1,,2", "1.5", "0-x"})
    EXPECT_THROW(parse_id_list(bad), std::invalid_argument) << bad;
}

TEST(ProcessFlags, OverridesRoundTripThroughArguments) {
  RunOverrides o;
  o.seed = 42;
  o.robots = 7;
  o.strategy = "fixed";
  o.max_time_s = 12.5;
  o.control_period_steps = 3;
  const auto args = o.as_args();
  CLI::App app;
  RunOverrides back;
  add_override_flags(app, back);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  app.parse(reversed);
  EXPECT_EQ(back.seed, o.seed);
  EXPECT_EQ(back.robots, o.robots);
  EXPECT_EQ(back.strategy, o.strategy);
  EXPECT_EQ(back.max_time_s, o.max_time_s);
  EXPECT_EQ(back.control_period_steps, o.control_period_steps);
  EXPECT_FALSE(back.targets.has_value());
}

TEST(ProcessFlags, SetFlagsRoundTripInOrderAndDecideTheHash) {
  RunOverrides o;
  o.sets = {"controller.potential_field.k_rep=2", "arena={width_m: 30, height_m: 30}", "robots=4"};
  o.robots = 6;
  const auto args = o.as_args();
  CLI::App app;
  RunOverrides back;
  add_override_flags(app, back);
  std::string scenario;
  app.add_option("scenario", scenario);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  reversed.insert(reversed.begin(), "paper.yaml");  // a positional after the flags stays one
  app.parse(reversed);
  EXPECT_EQ(back.sets, o.sets);
  EXPECT_EQ(scenario, "paper.yaml");
  const std::string file = LEVYSWARM_CONFIG_DIR "/paper.yaml";
  const config::RunConfig run = resolve_run_config(file, back);
  EXPECT_DOUBLE_EQ(run.controller.potential_field.k_rep, 2.0);
  EXPECT_DOUBLE_EQ(run.scenario.arena.width_m, 30.0);
  EXPECT_EQ(run.scenario.robot_count, 6) << "--robots wins over --set robots";
  RunOverrides other = back;
  other.sets[0] = "controller.potential_field.k_rep=3";
  EXPECT_NE(config::run_hash(run), config::run_hash(resolve_run_config(file, other)));
  EXPECT_EQ(config::run_hash(run), config::run_hash(resolve_run_config(file, back)));
  RunOverrides bad;
  bad.sets = {"controller.potential_field.k_rep=-1"};
  try {
    resolve_run_config(file, bad);
    ADD_FAILURE() << "accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "--set controller.potential_field.k_rep: expected a number >= 0, got -1");
  }
}

TEST(ProcessFlags, OverridesApplyAndChangeTheRunHash) {
  const std::string file = LEVYSWARM_CONFIG_DIR "/paper.yaml";
  const config::RunConfig plain = resolve_run_config(file, {});
  RunOverrides o;
  o.robots = 3;
  o.seed = 9;
  const config::RunConfig changed = resolve_run_config(file, o);
  EXPECT_EQ(changed.scenario.robot_count, 3);
  EXPECT_EQ(changed.seed, 9u);
  EXPECT_NE(config::run_hash(plain), config::run_hash(changed));
  EXPECT_EQ(config::run_hash(changed), config::run_hash(resolve_run_config(file, o)));
  RunOverrides bad;
  bad.max_time_s = -1;
  EXPECT_THROW(resolve_run_config(file, bad), config::ConfigError);
}

TEST(ProcessFlags, BusArgumentsRoundTrip) {
  bus::BusOptions b;
  b.domain = 17;
  b.discovery_server = "127.0.0.1:11828";
  CLI::App app;
  bus::BusOptions back;
  add_bus_flags(app, back);
  auto args = bus_args(b);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  app.parse(reversed);
  EXPECT_EQ(back.domain, 17);
  EXPECT_EQ(back.discovery_server, b.discovery_server);
  std::string host;
  int port = 0;
  bus::parse_host_port("localhost:7400", host, port);
  EXPECT_EQ(host, "127.0.0.1");
  EXPECT_EQ(port, 7400);
  EXPECT_THROW(bus::parse_host_port("nohost", host, port), bus::BusError);
  EXPECT_THROW(bus::parse_host_port("1.2.3.4:99999", host, port), bus::BusError);
}

}  // namespace
}  // namespace levyswarm::process
