#pragma once
// The distributed run on one machine: a Discovery Server in this process, then the world, the
// beacon and one agent process per robot (or per group of robots), all stopped on exit.

#include <atomic>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "levyswarm/bus/participant.h"
#include "levyswarm/process/process_flags.h"

namespace levyswarm::cli {

struct LaunchOptions {
  std::string scenario_file;
  config::RunOverrides overrides;
  bus::BusOptions bus;             ///< domain < 0: choose a free one on this host
  /// Robots per agent process; 0: lockstep.robots_per_topic (1 unless set: one process per robot).
  int robots_per_agent_process = 0;
  double discovery_timeout_s = 60.0;
  double step_deadline_s = 5.0;
  bool discovery_server = true;    ///< run a Discovery Server here (else multicast discovery)
  bool quiet = false;
  bool verbose_agents = false;     ///< let every agent log (noisy with many robots)
  /// With the Discovery Server here, agent processes start this many at a time, each wave once
  /// the server knows the last (or all but a fifth of a wave, its count still for 2 s) and its
  /// receive backlog is small, or after start_wave_timeout_s: 200 processes started at once
  /// starve the server of CPU and discovery collapses (bench/RESULTS.md).
  int start_wave = 25;
  double start_wave_timeout_s = 10.0;  ///< the longest wait for one wave, in seconds
  /// Niceness of the agent processes (levyswarm-agent --nice, 0-19; 0: the launcher's own).
  /// Hundreds of agents at the world's priority take CPU that its discovery and the Discovery
  /// Server's need; lowering theirs moved where 300 processes stall, and did not make 400 or 500
  /// start (bench/RESULTS.md, "Issue 23 item 6"), so it is not the default.
  int agent_nice = 0;
  /// Seconds between the starts of the beacon and of each agent process (0: all at once). A
  /// secure start does one authentication handshake per pair of participants, and with all of
  /// them at once Fast DDS 2.9 left a pair's endpoints unmatched far more often (docs/security.md).
  double start_gap_s = 0;
  std::string trajectory_file;     ///< handed to the world process
  std::string scene_file;          ///< handed to the world process (--scene): the picture's scene
  int observers = 0;               ///< world: recorders/views to wait for before the first step
  double pace = 0;                 ///< world: at most this many simulated s per wall s (0: no limit)
  /// Called once the run's domain and discovery are settled, before any process starts (the
  /// recorder and view of `run --record/--view` join the bus here).
  std::function<void(const bus::BusOptions&)> on_bus_ready;
};

/// Runs the trial; returns the world's JSON line in json_line and the exit code to give
/// (bus::kExitRefused, with one line on stderr and nothing started, when another run of this
/// host holds the given domain; bus::kExitUsage for a missing or foreign keystore).
/// Throws std::runtime_error when a process cannot be started.
int launch(const LaunchOptions& options, const std::atomic<bool>& stop, std::string& json_line);

/// The folder of levyswarm's executables ($LEVYSWARM_BIN_DIR, else the build's bin/).
std::string bin_dir();

/// Takes span consecutive DDS domains d..d+span-1 that no other levyswarm run on this host
/// holds (a lock file per domain in /tmp, held until the process ends); returns d.
int claim_free_domain(int first = 10, int last = 200, int span = 1);

/// How many consecutive domains' port ranges the participant ids 0..max_participant_id use
/// (1 up to id 119; a run of 200 one-robot agents needs 2).
int domains_spanned(int max_participant_id);

/// Marks domains first .. first+span-1 as used by this process (a replay given --domain), so
/// that runs on this host pass them by (claim_free_domain) or are refused (lock_given_domains).
void mark_domains_in_use(int first, int span);

/// The lock files of the domains a run was given (--domain), held until this is destroyed.
class DomainLocks {
 public:
  DomainLocks() = default;
  DomainLocks(DomainLocks&& other) noexcept;
  DomainLocks& operator=(DomainLocks&& other) noexcept {
    std::swap(fds_, other.fds_);
    return *this;
  }
  ~DomainLocks();

 private:
  friend DomainLocks lock_given_domains(int first, int span, int& held);
  std::vector<int> fds_;
};

/// Locks domains first .. first+span-1 for this run, exclusively, so that another levyswarm
/// run on this host, given one of them or choosing a free one, is refused or passes them by.
/// When a run already holds one, returns no locks and sets held to that domain (else -1).
DomainLocks lock_given_domains(int first, int span, int& held);

/// The enclave name of every process a run of `robots` robots starts (world, beacon, agents).
std::vector<std::string> enclave_names(int robots, int robots_per_process);

/// Checks every enclave of names in keystore dir (bus::check_enclave) and that they share one
/// CA; throws bus::BusError with one line naming the file.
void check_keystore(const std::string& dir, const std::vector<std::string>& names);

}  // namespace levyswarm::cli
