#include "discovery_command.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>

#include <CLI/CLI.hpp>

#include "levyswarm/bus/exit_codes.h"
#include "levyswarm/bus/peer_events.h"
#include "levyswarm/bus/topics.h"
#include "levyswarm/process/process_flags.h"

namespace levyswarm::cli {

CLI::App* add_discovery_server(CLI::App& app, DiscoveryServerOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "discovery-server",
      "Run a Fast DDS Discovery Server until SIGINT or SIGTERM, for hosts without multicast. "
      "Give every process --discovery-server IP:PORT (or ROS_DISCOVERY_SERVER=IP:PORT) with an "
      "address of this host that they can reach.");
  sub->add_option("--listen", o.listen,
                  "IP:PORT to listen on (UDP); 0.0.0.0 listens on every interface")
      ->capture_default_str();
  process::add_bus_flags(*sub, o.bus);
  sub->remove_option(sub->get_option("--discovery-server"));
  sub->add_flag("-v,--verbose", o.verbose, "log every participant that joins or leaves");
  return sub;
}

int run_discovery_server(const DiscoveryServerOptions& o, const std::atomic<bool>& stop) {
  std::string host;
  int port = 0;
  bus::parse_host_port(o.listen, host, port);
  bus::BusOptions bo = o.bus;
  bo.discovery_server.clear();
  bo.name = "discovery_server";
  if (bo.participant_id < 0) bo.participant_id = bus::kLauncherParticipantId;
  // Logs every participant that joins or leaves, for an operator watching a swarm come up; it
  // outlives the participant, which may call it while it is deleted.
  bus::PeerEvents log([](const std::string& name, bus::PeerEvent e) {
    std::fprintf(stderr, "levyswarm discovery-server: %s %s\n", name.c_str(), bus::to_string(e));
  });
  std::unique_ptr<bus::Participant> server;
  try {
    server = bus::Participant::discovery_server(bo, host, port);
  } catch (const bus::BusError& e) {
    throw bus::BusError(std::string(e.what()) + "; is " + host + ":" + std::to_string(port) +
                        " an address of this host, and is the port free?");
  }
  if (o.verbose) log.listen_to(*server);
  const std::string reach = (host == "0.0.0.0" ? std::string("ADDRESS_OF_THIS_HOST") : host) + ":" +
                            std::to_string(port);
  std::fprintf(stderr,
               "levyswarm discovery-server: listening on %s:%d (UDP), domain %d, profile %s; "
               "clients: --discovery-server %s or ROS_DISCOVERY_SERVER=%s\n",
               host.c_str(), port, bo.domain, bo.participant_profile.c_str(), reach.c_str(),
               reach.c_str());
  while (!stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  server->get()->set_listener(nullptr);
  server.reset();
  std::fprintf(stderr, "levyswarm discovery-server: stopped\n");
  return bus::kExitOk;
}

}  // namespace levyswarm::cli
