// levyswarm-recorder: joins a running swarm and records its bus to an MCAP file until
// SIGINT/SIGTERM, --duration, or (with --until-finished) the world's "finished".

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <thread>

#include <CLI/CLI.hpp>

#include "bus_tap.h"
#include "host_domains.h"
#include "levyswarm/bus/exit_codes.h"
#include "levyswarm/process/command_line.h"
#include "levyswarm/process/process_flags.h"
#include "levyswarm/process/run_main.h"

int main(int argc, char** argv) {
  using namespace levyswarm;
  CLI::App app{"levyswarm-recorder: record every topic of a running swarm to an MCAP file "
               "(raw CDR, ros2idl schemas, simulated time)"};
  std::string file;
  bus::BusOptions bo;
  double duration_s = 0;
  bool until_finished = false, quiet = false;
  app.add_option("file", file, "the recording, e.g. run.mcap (written as FILE.part, renamed when done)")
      ->required()
      ->check(process::file_extension({".mcap"}));
  bo.domain = -1;
  process::add_bus_flags(app, bo);
  app.get_option("--domain")->description(
      "DDS domain id (0-232); default: the one that a levyswarm run on this host holds");
  app.add_option("--duration", duration_s, "stop after this many wall-clock seconds (0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--until-finished", until_finished, "stop when the world says the run finished or failed");
  app.add_flag("-q,--quiet", quiet, "no summary on stderr");
  if (const auto code = process::parse_command_line(app, argc, argv, "levyswarm-recorder")) return *code;
  const auto& stop = process::install_stop_signals();
  return process::run_main("levyswarm-recorder", [&]() -> int {
    std::string domain_line;
    try {
      domain_line = record::settle_observed_bus(bo, "levyswarm-recorder");
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return bus::kExitUsage;
    }
    record::McapSink sink(file);
    if (bo.name.empty()) bo.name = "recorder";
    record::BusTap recorder(bo, {&sink});
    const auto start = std::chrono::steady_clock::now();
    if (!quiet) std::fprintf(stderr, "%s; recording to %s\n", domain_line.c_str(), file.c_str());
    while (!stop) {
      if (until_finished && recorder.swarm_finished()) break;
      if (duration_s > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(duration_s))
        break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (until_finished && recorder.swarm_finished())
      std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last samples in flight
    recorder.close();
    sink.close();
    const auto s = recorder.stats();
    if (!quiet)
      std::fprintf(stderr, "levyswarm-recorder: %llu messages on %llu topics written to %s\n",
                   static_cast<unsigned long long>(s.messages), static_cast<unsigned long long>(s.topics),
                   file.c_str());
    return bus::kExitOk;  // Ctrl-C is how a recording is ended: the file is complete
  });
}
