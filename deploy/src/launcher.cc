#include "launcher.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include <condition_variable>
#include <mutex>


#include "levyswarm/bus/exit_codes.h"
#include "levyswarm/bus/peer_events.h"
#include "levyswarm/bus/security.h"
#include "levyswarm/sim/json_text.h"
#include "levyswarm/sim/trial.h"
#include "levyswarm/bus/topics.h"

extern char** environ;

namespace levyswarm::cli {

#ifndef LEVYSWARM_BIN_DIR
#define LEVYSWARM_BIN_DIR "."
#endif

std::string bin_dir() {
  if (const char* env = std::getenv("LEVYSWARM_BIN_DIR"); env && *env) return env;
  return LEVYSWARM_BIN_DIR;
}

namespace {

// The lock file of DDS domain d on this host, opened (or -1): what claim_free_domain and
// mark_domains_in_use lock, exclusively and shared.
int open_domain_lock(int d) {
  const std::string path = "/tmp/levyswarm-domain-" + std::to_string(d) + ".lock";
  return ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
}

}  // namespace

int claim_free_domain(int first, int last, int span) {
  span = std::max(1, span);
  for (int d = first; d + span - 1 <= last; ++d) {
    std::vector<int> fds;
    for (int s = d; s < d + span; ++s) {
      const int fd = open_domain_lock(s);
      if (fd < 0) break;
      if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        ::close(fd);
        break;
      }
      fds.push_back(fd);
    }
    if (static_cast<int>(fds.size()) == span) return d;  // the fds stay open: the locks are ours
    for (int fd : fds) ::close(fd);
  }
  throw std::runtime_error("no " + std::to_string(span) + " free DDS domain(s) in a row in " +
                           std::to_string(first) + ".." + std::to_string(last) +
                           " (too many runs on this host?)");
}

void mark_domains_in_use(int first, int span) {
  // A shared lock, for the life of the process: claim_free_domain passes these domains by, and
  // a run given one of them (lock_given_domains, exclusive) is refused.
  for (int s = first; s < first + std::max(1, span); ++s) {
    const int fd = open_domain_lock(s);
    if (fd >= 0 && ::flock(fd, LOCK_SH | LOCK_NB) != 0) ::close(fd);
  }
}

DomainLocks::DomainLocks(DomainLocks&& other) noexcept : fds_(std::move(other.fds_)) { other.fds_.clear(); }

DomainLocks::~DomainLocks() {
  for (int fd : fds_) ::close(fd);
}

DomainLocks lock_given_domains(int first, int span, int& held) {
  // Exclusive, like claim_free_domain's: a second run on a domain that a run of this host holds
  // (by default or by --domain) would mix their samples, so it is refused instead.
  DomainLocks locks;
  held = -1;
  for (int s = first; s < first + std::max(1, span); ++s) {
    const int fd = open_domain_lock(s);
    if (fd < 0) continue;  // no /tmp to lock in: nothing to coordinate with either
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      held = s;
      return DomainLocks();  // releases what was taken
    }
    locks.fds_.push_back(fd);
  }
  return locks;
}

std::vector<std::string> enclave_names(int robots, int robots_per_process) {
  const int group = std::max(1, robots_per_process);
  std::vector<std::string> names = {"world", "beacon"};
  for (int first = 0; first < robots; first += group) {
    const int last = std::min(robots, first + group) - 1;
    names.push_back("agent_" + std::to_string(first) + (first == last ? "" : "-" + std::to_string(last)));
  }
  return names;
}

void check_keystore(const std::string& dir, const std::vector<std::string>& names) {
  auto slurp = [](const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  std::string ca, ca_file;
  for (const auto& name : names) {
    const bus::EnclaveFiles f = bus::check_enclave(dir, name);
    // Each enclave verifies against its own copy of the CA; enclaves of two keystores would
    // pass alone and never authenticate each other (a discovery barrier timeout, no error).
    const std::string this_ca = slurp(f.identity_ca);
    if (ca_file.empty()) {
      ca = this_ca;
      ca_file = f.identity_ca;
    } else if (this_ca != ca || slurp(f.permissions_ca) != ca) {
      throw bus::BusError("security: " + f.identity_ca + ": another CA than " + ca_file +
                          "'s (enclaves of two keystores?): its participant would never be "
                          "matched; add it again with levyswarm keys add " + dir + " " + name);
    }
  }
}

int domains_spanned(int max_participant_id) {
  // RTPS ports of domain d, participant p: 7400 + 250 d + {0, 1, 10 + 2 p, 11 + 2 p}; past
  // p = 119 they fall into domain d + 1's range (FASTDDS-NOTES trap 2).
  return (11 + 2 * std::max(0, max_participant_id)) / 250 + 1;
}

namespace {

using Clock = std::chrono::steady_clock;

// The Discovery Server's receive backlog below which the next wave of agents may start.
constexpr long kSettledBacklogBytes = 64 * 1024;
// How long the server's participant count must stand still before a wave a few joiners short
// (at most a fifth of a wave) is taken as complete.
constexpr auto kWaveQuiet = std::chrono::seconds(2);

struct Child {
  std::string name;
  pid_t pid = -1;
  bool exited = false;
  int status = 0;
};

// How many participants the Discovery Server in this process knows: the launcher starts the
// next wave of agents when the last one has joined.
class JoinCounter {
 public:
  // Listens to server's discovery; this outlives the server, which may call it while deleted.
  void listen_to(bus::Participant& server) { events_.listen_to(server); }
  void on_event(bus::PeerEvent e) {
    std::lock_guard lock(mutex_);
    count_ += e == bus::PeerEvent::kJoined ? 1 : -1;
    last_change_ = std::chrono::steady_clock::now();
    cv_.notify_all();
  }
  // Whether at least n participants are known and the count has not changed for quiet.
  bool steady_at(int n, std::chrono::steady_clock::duration quiet) {
    std::lock_guard lock(mutex_);
    return count_ >= n && std::chrono::steady_clock::now() - last_change_ > quiet;
  }
  // Waits until at least n participants are known, or until the deadline or stop; returns
  // whether they are.
  bool wait_for(int n, std::chrono::steady_clock::time_point deadline, const std::atomic<bool>& stop) {
    std::unique_lock lock(mutex_);
    while (count_ < n && !stop) {
      if (cv_.wait_until(lock, std::min(deadline, std::chrono::steady_clock::now() +
                                                      std::chrono::milliseconds(50))) ==
              std::cv_status::timeout &&
          std::chrono::steady_clock::now() >= deadline)
        break;
    }
    return count_ >= n;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  int count_ = 0;
  std::chrono::steady_clock::time_point last_change_ = std::chrono::steady_clock::now();
  bus::PeerEvents events_{[this](const std::string&, bus::PeerEvent e) { on_event(e); }};
};

// Bytes waiting in the receive queue of this host's UDP socket bound to port (Linux
// /proc/net/udp; 0 when there is none). The Discovery Server's backlog: it handles a few hundred
// messages a second, and its queue is where a start-up storm shows first.
long udp_receive_queue(int port) {
  std::FILE* f = std::fopen("/proc/net/udp", "r");
  if (!f) return 0;
  char line[512];
  long queued = 0;
  if (std::fgets(line, sizeof line, f)) {  // the header
    while (std::fgets(line, sizeof line, f)) {
      unsigned local_port = 0, tx = 0, rx = 0;
      if (std::sscanf(line, " %*d: %*x:%x %*x:%*x %*x %x:%x", &local_port, &tx, &rx) == 3 &&
          static_cast<int>(local_port) == port)
        queued += static_cast<long>(rx);
    }
  }
  std::fclose(f);
  return queued;
}

pid_t spawn(const std::vector<std::string>& args, int stdout_fd) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (stdout_fd >= 0) posix_spawn_file_actions_adddup2(&fa, stdout_fd, STDOUT_FILENO);
  // Fast DDS opens its sockets without close-on-exec: a child would hold the Discovery
  // Server's socket (and the domain locks) of this process for its whole life.
  posix_spawn_file_actions_addclosefrom_np(&fa, STDERR_FILENO + 1);
  // Children get default signal handling: Ctrl-C reaches them through the launcher only.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t def;
  sigemptyset(&def);
  sigaddset(&def, SIGINT);
  sigaddset(&def, SIGTERM);
  sigaddset(&def, SIGPIPE);
  posix_spawnattr_setsigdefault(&attr, &def);
  posix_spawnattr_setpgroup(&attr, 0);  // own group: a terminal's Ctrl-C goes to us alone
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(rc));
  return pid;
}

bool reap(Child& c) {
  if (c.exited) return true;
  int status = 0;
  if (::waitpid(c.pid, &status, WNOHANG) == c.pid) {
    c.exited = true;
    c.status = status;
  }
  return c.exited;
}

std::string describe_exit(const Child& c) {
  if (WIFEXITED(c.status)) return c.name + " exited with code " + std::to_string(WEXITSTATUS(c.status));
  if (WIFSIGNALED(c.status)) return c.name + " was killed by signal " + std::to_string(WTERMSIG(c.status));
  return c.name + " ended";
}

// Signals every live child, then waits up to grace for them; kills what is left.
void stop_all(std::vector<Child>& children, int sig, std::chrono::milliseconds grace) {
  for (auto& c : children)
    if (!reap(c)) ::kill(c.pid, sig);
  const auto until = Clock::now() + grace;
  for (;;) {
    bool all = true;
    for (auto& c : children) all = reap(c) && all;
    if (all) return;
    if (Clock::now() >= until) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (auto& c : children)
    if (!reap(c)) ::kill(c.pid, SIGKILL);
  for (auto& c : children) {
    if (!c.exited && ::waitpid(c.pid, &c.status, 0) == c.pid) c.exited = true;
  }
}

// The world's result with what every agent wrote: the paper's controller's counters, summed in
// robot id order (the embedded run's order), and the brains that failed. Without a robot's
// counters the line has no "controller" field (a warning says so, unless no brain keeps any: a
// Python brain's run).
std::string with_swarm_counters(const std::string& json_line, const std::vector<std::string>& files,
                                int robots) {
  std::vector<std::optional<agents::ControllerCounters>> by_robot(static_cast<size_t>(robots));
  nlohmann::ordered_json faults = nlohmann::ordered_json::array();
  bool any_counters = false;
  try {
    for (const auto& file : files) {
      std::ifstream in(file);
      if (!in) continue;
      const auto j = nlohmann::ordered_json::parse(in);
      for (const auto& r : j.at("robots")) {
        const int id = r.at("id").get<int>();
        if (id >= 0 && id < robots) by_robot[static_cast<size_t>(id)] = sim::counters_from_json(r.at("counters"));
        any_counters = true;
      }
      if (j.contains("brain_faults"))
        for (const auto& f : j.at("brain_faults")) faults.push_back(f);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "levyswarm: the agents' controller counters are unreadable (%s); the "
                         "result has no \"controller\" field\n", e.what());
    return json_line;
  }
  std::string line = json_line;
  if (!faults.empty()) {
    std::sort(faults.begin(), faults.end(),
              [](const auto& a, const auto& b) { return a.at("id").template get<int>() < b.at("id").template get<int>(); });
    const auto in = nlohmann::ordered_json::parse(json_line);
    nlohmann::ordered_json out;
    for (auto it = in.begin(); it != in.end(); ++it) {
      out[it.key()] = it.value();
      if (it.key() == "held_robots") out["brain_faults"] = faults;
    }
    line = sim::json_text(out);
  }
  if (!any_counters) return line;
  agents::ControllerCounters total;
  for (int id = 0; id < robots; ++id) {
    if (!by_robot[static_cast<size_t>(id)]) {
      std::fprintf(stderr, "levyswarm: robot %d's agent wrote no controller counters; the result "
                           "has no \"controller\" field\n", id);
      return line;
    }
    agents::accumulate(total, *by_robot[static_cast<size_t>(id)]);
  }
  return sim::with_controller(line, total);
}

// The argument lists of the run's processes: each its program, then the scenario, the overrides
// and the bus every process shares, then its own flags.
class Commands {
 public:
  Commands(const LaunchOptions& o, const bus::BusOptions& bo) : dir_(bin_dir()), common_{o.scenario_file} {
    for (const auto& a : o.overrides.as_args()) common_.push_back(a);
    for (const auto& a : process::bus_args(bo)) common_.push_back(a);
  }
  std::vector<std::string> of(const std::string& program, const std::vector<std::string>& own) const {
    std::vector<std::string> args = {dir_ + "/" + program};
    args.insert(args.end(), common_.begin(), common_.end());
    args.insert(args.end(), own.begin(), own.end());
    return args;
  }

 private:
  std::string dir_;
  std::vector<std::string> common_;
};

std::string number_arg(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::vector<std::string> world_flags(const LaunchOptions& o) {
  std::vector<std::string> f = {"--discovery-timeout", number_arg(o.discovery_timeout_s), "--step-deadline",
                                number_arg(o.step_deadline_s)};
  if (o.quiet) f.push_back("-q");
  if (!o.trajectory_file.empty()) f.insert(f.end(), {"--trajectory", o.trajectory_file});
  if (!o.scene_file.empty()) f.insert(f.end(), {"--scene", o.scene_file});
  if (o.observers > 0) f.insert(f.end(), {"--observers", std::to_string(o.observers)});
  if (o.pace > 0) f.insert(f.end(), {"--pace", number_arg(o.pace)});
  return f;
}

// A Discovery Server in this process (multicast discovery of 100+ processes takes a minute or
// never ends, FASTDDS-NOTES; clients of one server find each other in seconds), on offset 2 of
// the domain's RTPS port block, which nothing else uses (discovery multicast is +0, user
// multicast +1, participants' unicast ports start at +10), even when a large run spills its
// participants into the next domain's block. bo then names it.
std::unique_ptr<bus::Participant> start_discovery_server(bus::BusOptions& bo, JoinCounter& joined, int& port) {
  port = 7400 + 250 * bo.domain + 2;
  bus::BusOptions so = bo;
  so.name = "discovery_server";
  so.participant_id = bus::kLauncherParticipantId;
  auto server = bus::Participant::discovery_server(so, "127.0.0.1", port);
  joined.listen_to(*server);
  bo.discovery_server = "127.0.0.1:" + std::to_string(port);
  return server;
}

// Waits until the Discovery Server knows every participant started so far (the world, the
// beacon and started_agents agents) and its backlog has drained (joining is only a
// participant's first message), the wave's timeout, a stop, or the world's exit. A participant
// the server dropped (its lease ran out on a starved host) may never be counted again: a count a
// few short that stood still for kWaveQuiet is as complete as it gets, rather than making this
// and every later wave wait its full timeout.
void await_wave(const LaunchOptions& o, JoinCounter& joined, int server_port, int started_agents, int wave,
                Child& world, const std::atomic<bool>& stop) {
  const auto until =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.start_wave_timeout_s));
  const int expected = 2 + started_agents;
  const int nearly = expected - std::max(1, wave / 5);
  auto settled = [&] {
    const bool all = joined.wait_for(expected, std::min(until, Clock::now() + std::chrono::milliseconds(100)), stop);
    return (all || joined.steady_at(nearly, kWaveQuiet)) && udp_receive_queue(server_port) < kSettledBacklogBytes;
  };
  while (!settled() && !stop && Clock::now() < until && !reap(world)) {
  }
}

// The world's stdout (its JSON line), collected while every child is watched: a child that
// fails stops the run (failure says who), a stop is passed on as SIGINT. Returns when the world
// has exited.
std::string watch(std::vector<Child>& children, int world_out, const std::atomic<bool>& stop, std::string& failure) {
  std::string out;
  bool stopping = false;
  for (;;) {
    pollfd p{world_out, POLLIN, 0};
    if (::poll(&p, 1, 50) > 0) {
      char chunk[4096];
      const ssize_t got = ::read(world_out, chunk, sizeof chunk);
      if (got > 0) out.append(chunk, static_cast<std::size_t>(got));
    }
    if (stop && !stopping) {
      stopping = true;
      for (auto& c : children)
        if (!reap(c)) ::kill(c.pid, SIGINT);
    }
    if (reap(children[0])) break;
    for (std::size_t i = 1; i < children.size() && failure.empty(); ++i) {
      if (reap(children[i]) && !(WIFEXITED(children[i].status) && WEXITSTATUS(children[i].status) == 0))
        failure = describe_exit(children[i]);
    }
    if (!failure.empty() && !stopping) {
      stopping = true;
      ::kill(children[0].pid, SIGTERM);
    }
  }
  // Drain what the world wrote last.
  for (;;) {
    char chunk[4096];
    const ssize_t got = ::read(world_out, chunk, sizeof chunk);
    if (got <= 0) break;
    out.append(chunk, static_cast<std::size_t>(got));
  }
  return out;
}

// The others stop by themselves on the world's "finished"; whoever has not within 5 s is
// stopped. A participant that is killed leaves its segments in /dev/shm, and leaving 200 peers
// takes seconds on a loaded host: each child has time to close before the SIGKILL.
void wind_down(std::vector<Child>& children) {
  const auto until = Clock::now() + std::chrono::seconds(5);
  for (bool all = false; !all && Clock::now() < until;) {
    all = true;
    for (auto& c : children) all = reap(c) && all;
    if (!all) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  stop_all(children, SIGTERM, std::chrono::milliseconds(3000 + 25 * static_cast<int>(children.size())));
}

}  // namespace

int launch(const LaunchOptions& o, const std::atomic<bool>& stop, std::string& json_line) {
  const config::RunConfig run = config::resolve_run_config(o.scenario_file, o.overrides);
  const int robots = run.scenario.robot_count;
  bus::BusOptions bo = o.bus;
  const int group = o.robots_per_agent_process > 0 ? o.robots_per_agent_process : run.lockstep.robots_per_topic;
  // Robots that share their topics (lockstep.robots_per_topic) share an agent process.
  if (const int k = run.lockstep.robots_per_topic; k > 1) {
    if (group % k != 0 && group < robots) {
      std::fprintf(stderr, "levyswarm: --robots-per-process %d must be a multiple of lockstep.robots_per_topic "
                           "(%d): robots that share their topics share an agent process\n", group, k);
      return bus::kExitUsage;
    }
    if (!bus::resolve_security_dir(bo.security_dir).empty()) {
      std::fprintf(stderr, "levyswarm: lockstep.robots_per_topic > 1 cannot run with --security: the "
                           "keystore's permissions grant each robot's own topics (levyswarm keys init)\n");
      return bus::kExitUsage;
    }
  }
  // An agent's participant id is kFirstAgentParticipantId + its first robot's id.
  const int max_participant_id = bus::kFirstAgentParticipantId + (robots - 1) / group * group;
  DomainLocks given_domain_locks;  // a --domain run holds its domains' locks until it ends
  if (bo.domain < 0) {
    bo.domain = claim_free_domain(10, 200, domains_spanned(max_participant_id));
  } else {
    int held = -1;
    given_domain_locks = lock_given_domains(bo.domain, domains_spanned(max_participant_id), held);
    if (held >= 0) {
      std::fprintf(stderr, "levyswarm: DDS domain %d is in use by another levyswarm run on this "
                           "host (/tmp/levyswarm-domain-%d.lock is locked): give another --domain, "
                           "or none for a free one\n", held, held);
      return bus::kExitRefused;
    }
  }
  // The keystore once, here, rather than the same error from every process it would start.
  if (const std::string dir = bus::resolve_security_dir(bo.security_dir); !dir.empty()) {
    try {
      check_keystore(dir, enclave_names(robots, group));
    } catch (const bus::BusError& e) {
      std::fprintf(stderr, "levyswarm: %s\n", e.what());
      return bus::kExitUsage;
    }
  }

  JoinCounter joined;  // outlives the server, whose threads call it
  int server_port = -1;
  std::unique_ptr<bus::Participant> server;
  if (o.discovery_server && bo.discovery_server.empty()) server = start_discovery_server(bo, joined, server_port);
  if (o.on_bus_ready) o.on_bus_ready(bo);
  const Commands commands(o, bo);

  // Each agent writes its brains' controller counters here at its end; the result sums them.
  char counters_template[] = "/tmp/levyswarm-counters-XXXXXX";
  const char* counters_dir = ::mkdtemp(counters_template);
  struct RemoveDir {
    const char* path;
    ~RemoveDir() {
      std::error_code ignored;
      if (path) std::filesystem::remove_all(path, ignored);
    }
  } remove_counters{counters_dir};
  std::vector<std::string> counter_files;

  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) throw std::runtime_error("cannot create a pipe");
  std::vector<Child> children;
  auto start = [&](const std::string& name, const std::vector<std::string>& args, int out_fd) {
    children.push_back({name, spawn(args, out_fd)});
  };
  // The gap before the next start; false once stopped or the world has exited (bad input).
  auto gap = [&] {
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(o.start_gap_s));
    while (Clock::now() < until && !stop && !reap(children[0]))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return !stop && !children[0].exited;
  };
  try {
    start("the world", commands.of("levyswarm-world", world_flags(o)), pipe_fds[1]);
    ::close(pipe_fds[1]);
    // Spaced starts end early on a stop or the world's exit: watch() reports either.
    const bool spaced = o.start_gap_s > 0;
    bool going = !spaced || gap();
    if (going) start("the beacon", commands.of("levyswarm-beacon", {"-q"}), -1);
    const int wave = std::max(1, o.start_wave);
    int started_agents = 0;
    for (int first = 0; going && first < robots; first += group) {
      if (spaced && !(going = gap())) break;
      if (server && started_agents > 0 && started_agents % wave == 0) {
        // A world that has already exited (bad input) ends the waiting: watch() reports it.
        await_wave(o, joined, server_port, started_agents, wave, children[0], stop);
        if (stop || children[0].exited) break;
      }
      ++started_agents;
      const int last = std::min(robots, first + group) - 1;
      std::vector<std::string> flags;
      if (first == last) flags = {"--id", std::to_string(first)};
      else flags = {"--ids", std::to_string(first) + "-" + std::to_string(last)};
      if (!o.verbose_agents) flags.push_back("-q");
      flags.insert(flags.end(), {"--step-deadline", number_arg(o.step_deadline_s)});
      if (o.agent_nice > 0) flags.insert(flags.end(), {"--nice", std::to_string(o.agent_nice)});
      if (counters_dir) {
        counter_files.push_back(std::string(counters_dir) + "/agent-" + std::to_string(first) + ".json");
        flags.insert(flags.end(), {"--counters", counter_files.back()});
      }
      start("agent " + flags[1], commands.of("levyswarm-agent", flags), -1);
    }
  } catch (...) {
    stop_all(children, SIGTERM, std::chrono::milliseconds(2000));
    ::close(pipe_fds[0]);
    throw;
  }

  std::string failure;
  const std::string out = watch(children, pipe_fds[0], stop, failure);
  ::close(pipe_fds[0]);
  wind_down(children);
  server.reset();

  const auto nl = out.find('\n');
  json_line = out.substr(0, nl);
  const Child& world = children[0];
  if (!json_line.empty() && failure.empty() && !stop)
    json_line = with_swarm_counters(json_line, counter_files, robots);
  if (!failure.empty()) throw std::runtime_error(failure + "; the run was stopped");
  int code = bus::kExitOk;
  if (!(WIFEXITED(world.status) && WEXITSTATUS(world.status) == 0)) {
    if (stop) return bus::kExitInterrupted;
    code = WIFEXITED(world.status) ? WEXITSTATUS(world.status) : bus::kExitFailure;
    if (code == 0) code = bus::kExitFailure;
  }
  return code;
}

}  // namespace levyswarm::cli
