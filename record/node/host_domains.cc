#include "host_domains.h"

#include <fcntl.h>
#include <netinet/in.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <stdexcept>

namespace levyswarm::record {

std::vector<int> held_domains(const std::string& dir) {
  std::vector<int> held;
  static const std::regex name(R"(levyswarm-domain-(\d{1,3})\.lock)");
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    std::smatch m;
    const std::string file = e.path().filename().string();
    if (!std::regex_match(file, m, name)) continue;
    const int fd = ::open(e.path().c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) continue;
    // Shared or exclusive, any lock of another process makes this one fail.
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK) held.push_back(std::stoi(m[1]));
    ::close(fd);  // releases the probe's lock, if it got one
  }
  std::sort(held.begin(), held.end());
  return held;
}

int observed_domain(const std::vector<int>& held, const std::string& who) {
  if (held.size() == 1) return held.front();
  if (held.empty())
    throw std::invalid_argument(who + ": no levyswarm run holds a DDS domain on this host "
                                "(no locked /tmp/levyswarm-domain-N.lock); give --domain N");
  std::string list;
  for (int d : held) list += (list.empty() ? "" : ", ") + std::to_string(d);
  throw std::invalid_argument(who + ": DDS domains " + list +
                              " are held by levyswarm processes on this host; give --domain N (one of them)");
}

std::string run_discovery_server(int domain) {
  const int port = 7400 + 250 * domain + 2;
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return "";
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  // Binding fails only if someone has the port: the run's server (nothing else uses offset 2).
  const bool taken = ::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 && errno == EADDRINUSE;
  ::close(fd);
  return taken ? "127.0.0.1:" + std::to_string(port) : "";
}

std::string settle_observed_bus(bus::BusOptions& bo, const std::string& who) {
  std::string why = "given by --domain";
  if (bo.domain < 0) {
    bo.domain = observed_domain(held_domains(), who);
    why = "the only one held on this host";
  }
  const char* env = std::getenv("ROS_DISCOVERY_SERVER");
  if (bo.discovery_server.empty() && !(env && *env)) bo.discovery_server = run_discovery_server(bo.domain);
  return who + ": DDS domain " + std::to_string(bo.domain) + " (" + why + ")" +
         (bo.discovery_server.empty() ? "" : ", Discovery Server " + bo.discovery_server);
}

}  // namespace levyswarm::record
