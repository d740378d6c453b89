#pragma once
// `levyswarm discovery-server --listen IP:PORT`: a Fast DDS Discovery Server for swarms that
// span hosts without multicast (containers, clouds). It is our own bus participant with our XML
// profile's enlarged buffers: the `fastdds discovery` tool's defaults drop datagrams
// (FASTDDS-NOTES trap 6).

#include <atomic>
#include <string>

#include <CLI/App.hpp>

#include "levyswarm/bus/participant.h"

namespace levyswarm::cli {

struct DiscoveryServerOptions {
  std::string listen = "0.0.0.0:11811";  ///< IP:PORT to listen on (UDP); 0.0.0.0: every interface
  bus::BusOptions bus;                   ///< domain and XML profile; discovery_server is unused
  bool verbose = false;                  ///< log every participant that joins or leaves
};

/// Adds the subcommand and its flags to app; the returned options are filled on parse.
CLI::App* add_discovery_server(CLI::App& app, DiscoveryServerOptions& options);

/// Serves until stop_requested is set (SIGINT or SIGTERM); returns the process exit code.
/// Throws bus::BusError for a bad address or a port already in use.
int run_discovery_server(const DiscoveryServerOptions& options,
                         const std::atomic<bool>& stop_requested);

}  // namespace levyswarm::cli
