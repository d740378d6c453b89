#pragma once
// Which DDS domains the levyswarm runs on this host hold, from the launcher's lock files
// (/tmp/levyswarm-domain-N.lock, locked by `levyswarm run`, `levyswarm replay` and the
// experiment runner for as long as they live), so that an observer started without --domain
// (`levyswarm view`, `levyswarm-recorder`) finds the one swarm there is.

#include <string>
#include <vector>

#include "levyswarm/bus/participant.h"

namespace levyswarm::record {

/// Where the launcher keeps its lock files.
inline constexpr const char* kDomainLockDir = "/tmp";

/// The domains whose lock file in dir someone holds, ascending. Probes each existing
/// levyswarm-domain-N.lock with a non-blocking exclusive flock, released at once; creates none.
std::vector<int> held_domains(const std::string& dir = kDomainLockDir);

/// The domain an observer joins when it was given none: the one held domain. Throws
/// std::invalid_argument (a usage error) naming the domains when there are none or several.
int observed_domain(const std::vector<int>& held, const std::string& who);

/// The Discovery Server a `levyswarm run` on domain d keeps (127.0.0.1:7400 + 250 d + 2), if that
/// UDP port is bound on this host, else "". A multicast swarm binds nothing there.
std::string run_discovery_server(int domain);

/// Fills bus.domain (when < 0: not given) and bus.discovery_server (when neither the flag nor
/// $ROS_DISCOVERY_SERVER gave one and the domain's run has its own server), and returns one line
/// for stderr saying which domain is watched and why.
std::string settle_observed_bus(bus::BusOptions& bus, const std::string& who);

}  // namespace levyswarm::record
