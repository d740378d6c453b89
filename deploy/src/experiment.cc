#include "experiment.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "levyswarm/agents/rng.h"
#include "levyswarm/bus/exit_codes.h"
#include "levyswarm/sim/atomic_file.h"
#include "levyswarm/sim/embedded_run.h"
#include "levyswarm/sim/json_text.h"
#include "levyswarm/experiment/source_fingerprint.h"
#include "launcher.h"
#include "levyswarm/bus/topics.h"

namespace levyswarm::experiment {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

using Clock = std::chrono::steady_clock;

std::string duration_text(double s) {
  if (!(s >= 0) || s > 1e7) return "--";
  const long total = static_cast<long>(s + 0.5);
  char buf[32];
  if (total >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", total / 3600, total / 60 % 60);
  } else if (total >= 60) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", total / 60, total % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lds", total);
  }
  return buf;
}

// Count, rate and ETA on stderr: one updating line on a terminal, a line every 10 s otherwise.
class ProgressBar {
 public:
  // done_before trials (censored_before of them censored) were finished by an earlier run: the
  // counts cover the whole experiment, the rate only this run's trials.
  ProgressBar(bool enabled, std::size_t total, std::size_t done_before, std::size_t censored_before)
      : enabled_(enabled), tty_(::isatty(2) != 0), total_(total), done_(done_before),
        before_(done_before), censored_(censored_before) {}

  void finished(bool censored, bool failed) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (failed) {
      ++failed_;
    } else {
      ++done_;
      if (censored) ++censored_;
    }
    print(false);
  }
  void note(const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!enabled_) return;
    std::fprintf(stderr, "%s%s\n", dirty_ ? "\n" : "", line.c_str());
    dirty_ = false;
  }
  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    print(true);
    if (dirty_) std::fputc('\n', stderr);
    dirty_ = false;
  }

 private:
  void print(bool force) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(tty_ ? 200 : 10000)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    const std::size_t here = done_ - before_;
    const double rate = wall > 0 ? static_cast<double>(here) / wall : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done_ - failed_) / rate : -1.0;
    constexpr int kWidth = 28;
    const int filled = total_ ? static_cast<int>(kWidth * done_ / total_) : kWidth;
    std::string bar(filled, '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "%s[%s] %zu/%zu trials  %.2f/s  ETA %s  elapsed %s  censored %zu%s%s",
                 tty_ ? "\r" : "", bar.c_str(), done_, total_, rate, duration_text(eta).c_str(),
                 duration_text(wall).c_str(), censored_,
                 failed_ ? ("  FAILED " + std::to_string(failed_)).c_str() : "", tty_ ? "  " : "\n");
    std::fflush(stderr);
    dirty_ = tty_;
  }

  std::mutex mutex_;
  bool enabled_;
  bool tty_;
  std::size_t total_;
  std::size_t done_;
  std::size_t before_;
  std::size_t censored_;
  std::size_t failed_ = 0;
  bool dirty_ = false;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_{};
};

Json factors_json(const ExperimentSpec& spec, const Condition& c) {
  Json f;
  if (spec.kind == Kind::kSwarm) {
    f["robots"] = c.robots;
    f["targets"] = c.targets;
    if (c.alpha_auto) {
      f["alpha"] = "auto";
    } else if (c.alpha) {
      f["alpha"] = *c.alpha;
    }
    for (const FactorSetting& s : c.settings) f[s.key] = Json::parse(s.json);
  } else {
    f["lambda_over_rv"] = c.lambda_over_rv;
    f["mu"] = c.mu;
  }
  return f;
}

Json manifest(const ExperimentSpec& spec) {
  char hash[19];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(spec.hash));
  Json m;
  m["name"] = spec.name;
  m["description"] = spec.description;
  m["kind"] = spec.kind == Kind::kSwarm ? "swarm" : "theory";
  m["file"] = spec.file.string();
  m["hash"] = hash;
  m["trials"] = spec.trials;
  m["first_seed"] = spec.first_seed;
  m["x"] = spec.x_factor;
  if (spec.kind == Kind::kSwarm) {
    m["scenario_file"] = spec.scenario_file.string();
    m["strategies"] = spec.strategies;
    if (!spec.strategy_settings.empty()) {
      Json settings = Json::object();
      for (const auto& [strategy, list] : spec.strategy_settings)
        for (const auto& s : list) settings[strategy][s.key] = Json::parse(s.json);
      m["strategy_settings"] = settings;
    }
    m["max_time_s"] = spec.max_time_s;
    if (spec.revisitable) m["measure"] = "finds_per_hour";  // only then: other manifests unchanged
    if (spec.control_period_steps) m["control_period_steps"] = *spec.control_period_steps;
  } else {
    Json t;
    t["sensing_range_m"] = spec.theory.sensing_range_m;
    t["targets_in_box"] = spec.theory.targets_in_box;
    t["finds_per_trial"] = spec.theory.finds;
    t["max_flights_per_trial"] = spec.theory.max_flights;
    m["theory"] = t;
  }
  Json a;
  a["declared"] = spec.analysis.declared;
  a["alpha"] = spec.analysis.alpha;
  a["equivalence_margin"] = spec.analysis.equivalence_margin;
  a["bootstrap_resamples"] = spec.analysis.resamples;
  a["seed"] = spec.analysis.seed;
  m["analysis"] = a;
  Json conds = Json::array();
  for (const auto& c : spec.conditions) {
    Json j;
    j["id"] = c.id;
    j["factors"] = factors_json(spec, c);
    conds.push_back(j);
  }
  m["conditions"] = conds;
  return m;
}

// The scenario file a trial of `strategy` in condition c runs (a derived copy in DIR/scenarios
// when the condition sets alpha or a key of factors:, or the strategy has settings of its own).
fs::path scenario_for(const ExperimentSpec& spec, const Condition& c, const std::string& strategy,
                      const fs::path& out) {
  if (!has_derived_scenario(spec, c, strategy)) return fs::absolute(spec.scenario_file);
  return fs::absolute(out / "scenarios" / (scenario_id(spec, c, strategy) + ".yaml"));
}

// Creates DIR and its manifest, or checks that DIR belongs to this experiment.
void prepare_out_dir(const ExperimentSpec& spec, const fs::path& out) {
  fs::create_directories(trials_dir(out));
  const Json m = manifest(spec);
  const fs::path manifest_file = out / "experiment.json";
  if (fs::exists(manifest_file)) {
    std::ifstream in(manifest_file);
    Json old;
    try {
      old = Json::parse(in);
    } catch (const std::exception&) {
      throw std::runtime_error(manifest_file.string() + ": not a levyswarm experiment manifest");
    }
    if (old.value("hash", "") != m["hash"].get<std::string>())
      throw std::runtime_error(out.string() + " holds results of another version of experiment '" +
                               old.value("name", "?") + "' (hash " + old.value("hash", "?") +
                               ", this file " + m["hash"].get<std::string>() +
                               "): use another --out, or move that folder away");
  } else {
    sim::write_file_atomically(manifest_file, sim::json_text(m, 2) + "\n");
  }
  // Every parameter, recorded beside the results: the experiment file and its scenario.
  sim::write_file_atomically(out / "experiment.yaml", spec.text);
  if (spec.kind == Kind::kSwarm) {
    sim::write_file_atomically(out / "scenario.yaml", spec.scenario_text);
    std::set<fs::path> written;  // strategies without settings of their own share one file
    for (const auto& c : spec.conditions)
      for (const auto& s : spec.strategies) {
        if (!has_derived_scenario(spec, c, s)) continue;
        const fs::path file = scenario_for(spec, c, s, out);
        if (!written.insert(file).second) continue;
        fs::create_directories(out / "scenarios");
        sim::write_file_atomically(file, condition_scenario_text(spec, c, s));
      }
  }
  // A kill between write and rename leaves "<file>.tmp.<pid>"; it was never a result.
  for (const auto& e : fs::directory_iterator(trials_dir(out)))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) fs::remove(e.path());
}

// What a resume needs of a trial file that holds a result.
struct RecordedTrial {
  bool censored = false;
  std::string fingerprint;  // "" in a record made before records carried one
  std::string commit;
  std::string scenario_hash;
};

// A trial file's record when it holds a result; nothing when it holds none (missing,
// unreadable, or an interrupted run, which a resume runs again).
std::optional<RecordedTrial> finished_trial(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    const Json j = Json::parse(in);
    if (!j.contains("run") || j["run"].value("interrupted", false)) return std::nullopt;
    RecordedTrial r;
    r.censored = j.value("censored", false);
    if (j.contains("code") && j["code"].is_object()) {
      r.fingerprint = j["code"].value("fingerprint", "");
      r.commit = j["code"].value("commit", "");
    }
    r.scenario_hash = j.value("scenario_hash", "");
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string hex16(uint64_t h) {
  char buf[19];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// Runs `levyswarm run ...` as a child process (a distributed trial: its launcher starts the
// world, beacon and agents). Fast DDS refuses two launchers' participants of the same id in one
// process, so parallel distributed trials each get a process of their own. Returns the exit code
// and the child's JSON line; SIGINT to the child when stop is set.
int run_child(const std::vector<std::string>& args, const fs::path& err_file,
              const std::atomic<bool>& stop, std::string& json) {
  int out_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  const int err_fd = ::open(err_file.c_str(), O_CREAT | O_WRONLY | O_TRUNC | O_CLOEXEC, 0644);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::dup2(out_pipe[1], 1);
    if (err_fd >= 0) ::dup2(err_fd, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  if (err_fd >= 0) ::close(err_fd);
  std::string text;
  bool signalled = false;
  Clock::time_point stop_sent{};
  for (;;) {
    pollfd pfd{out_pipe[0], POLLIN, 0};
    if (::poll(&pfd, 1, 100) > 0) {
      char buf[4096];
      const ssize_t n = ::read(out_pipe[0], buf, sizeof buf);
      if (n > 0) {
        text.append(buf, static_cast<std::size_t>(n));
        continue;
      }
      if (n == 0) break;  // EOF: the child closed stdout (it is exiting)
    }
    if (stop && !signalled) {
      ::kill(pid, SIGINT);
      signalled = true;
      stop_sent = Clock::now();
    }
    if (signalled && Clock::now() - stop_sent > std::chrono::seconds(30)) ::kill(pid, SIGKILL);
  }
  ::close(out_pipe[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  for (std::istringstream lines(text); std::getline(lines, json);)
    if (!json.empty() && json.front() == '{') break;
  if (json.empty() || json.front() != '{') json.clear();
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Each trial's resolved_hash, computed once per condition and strategy (the seed mixed in after):
// resolving a scenario estimates FL's mean step from 100,000 draws.
std::vector<uint64_t> resolved_hashes(const ExperimentSpec& spec, const std::vector<TrialSpec>& all,
                                      const fs::path& out) {
  std::map<std::pair<std::size_t, std::string>, uint64_t> per_group;
  std::vector<uint64_t> out_hashes;
  for (const auto& t : all) {
    const auto group = std::make_pair(t.condition, t.strategy);
    auto it = per_group.find(group);
    if (it == per_group.end()) {
      TrialSpec first = t;
      first.seed = 0;
      const fs::path scenario =
          spec.kind == Kind::kSwarm ? scenario_for(spec, spec.conditions[t.condition], t.strategy, out) : fs::path();
      it = per_group.emplace(group, resolved_hash(spec, first, scenario)).first;
    }
    out_hashes.push_back(mix64(it->second ^ mix64(t.seed + 0x9e3779b97f4a7c15ULL)));
  }
  return out_hashes;
}

bool is_censored(const ExperimentSpec& spec, const Json& run) {
  // Where targets regrow a trial runs to its limit by design: its rate is measured, not cut.
  if (spec.kind == Kind::kSwarm) return !run.contains("revisit") && !run.value("all_found", false);
  return run.value("budget_exhausted", false);
}

}  // namespace

fs::path trials_dir(const fs::path& out_dir) { return out_dir / "trials"; }

FinishedTrials scan_trials(const std::vector<TrialSpec>& all, const fs::path& out_dir,
                           const std::vector<uint64_t>& resolved_hashes) {
  if (resolved_hashes.size() != all.size())
    throw std::logic_error("scan_trials: one resolved hash per trial expected");
  FinishedTrials f;
  const std::string& code = code_fingerprint().fingerprint;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const TrialSpec& t = all[i];
    const auto recorded = finished_trial(trials_dir(out_dir) / (t.key + ".json"));
    if (!recorded) {
      f.pending.push_back(t);
      continue;
    }
    const bool same_code = recorded->fingerprint == code;
    const bool same_scenario = recorded->scenario_hash == hex16(resolved_hashes[i]);
    if (!same_code || !same_scenario) {
      f.stale.push_back({t, recorded->fingerprint, recorded->commit, same_scenario});
      continue;
    }
    ++f.finished;
    if (recorded->censored) ++f.censored;
  }
  return f;
}

std::string stale_message(const fs::path& out_dir, const FinishedTrials& f) {
  const StaleTrial& s = f.stale.front();
  const CodeFingerprint& now = code_fingerprint();
  std::string why;
  if (s.fingerprint != now.fingerprint)
    why = "made by code " + (s.fingerprint.empty() ? std::string("with no fingerprint (an older record)")
                                                   : s.fingerprint + " (commit " + s.commit + ")") +
          ", this binary is " + now.fingerprint + " (commit " + now.commit + ")";
  if (!s.same_scenario) why += std::string(why.empty() ? "" : "; ") + "its resolved scenario differs";
  return out_dir.string() + ": " + std::to_string(f.stale.size()) + " finished trial(s) are stale (" +
         s.trial.key + ": " + why + "): rerun them with --rerun-stale, or use another --out";
}

std::string trial_record(const ExperimentSpec& spec, const TrialSpec& t, const std::string& run_json,
                         uint64_t resolved_hash) {
  const Condition& c = spec.conditions[t.condition];
  const Json run = Json::parse(run_json);
  if (run.value("interrupted", false))
    throw std::runtime_error("trial " + t.key + " was interrupted: not a result (a rerun runs it again)");
  if (!run.value("complete", true))
    throw std::runtime_error("trial " + t.key + " is incomplete (" + run.value("incomplete_reason", std::string()) +
                             "): not a result (a rerun runs it again)");
  Json j;
  j["experiment"] = spec.name;
  j["condition"] = c.id;
  j["factors"] = factors_json(spec, c);
  if (!t.strategy.empty()) j["strategy"] = t.strategy;
  j["seed"] = t.seed;
  j["censored"] = is_censored(spec, run);
  const CodeFingerprint& code = code_fingerprint();
  Json jc;
  jc["fingerprint"] = code.fingerprint;
  jc["commit"] = code.commit;
  jc["dirty"] = code.dirty;
  jc["build"] = code.build;
  j["code"] = jc;
  j["scenario_hash"] = hex16(resolved_hash);
  j["run"] = run;
  return sim::json_text(j) + "\n";
}

std::string run_theory_trial(const ExperimentSpec& spec, const TrialSpec& t) {
  const Condition& c = spec.conditions[t.condition];
  const auto start = Clock::now();
  const TheoryResult r = simulate_viswanathan(theory_params(spec, c), t.seed);
  Json j;
  j["seed"] = t.seed;
  j["mu"] = c.mu;
  j["lambda_over_rv"] = c.lambda_over_rv;
  j["finds"] = r.finds;
  j["flights"] = r.flights;
  j["truncated_flights"] = r.truncated_flights;
  j["capped_flights"] = r.capped_flights;
  j["distance_m"] = r.distance_m;
  j["eta_per_m"] = r.eta_per_m;
  j["eta_lambda"] = r.eta_lambda;
  j["box_side_m"] = r.box_side_m;
  j["budget_exhausted"] = r.budget_exhausted;
  j["wall_time_s"] = std::chrono::duration<double>(Clock::now() - start).count();
  return sim::json_text(j);
}

CLI::App* add_experiment(CLI::App& app, ExperimentOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "experiment",
      "Run every trial of an experiment file (config/experiments/*.yaml), J at a time. Each "
      "finished trial is written at once, atomically, to DIR/trials/; a rerun with the same DIR "
      "skips the trials already there. Then `levyswarm report DIR`.");
  sub->add_option("file", o.file, "experiment YAML, e.g. config/experiments/fig8.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-j,--jobs", o.jobs, "trials at a time")->check(CLI::Range(1, 256))->capture_default_str();
  sub->add_option("-o,--out", o.out_dir, "output folder (default: results/<experiment name>)");
  auto* embedded = sub->add_flag("--embedded", o.embedded_flag,
                                 "every trial in this process, one thread per job (the default)");
  auto* distributed = sub->add_flag("--distributed", o.distributed,
                                    "every swarm trial as a distributed run (world, beacon and agent "
                                    "processes on DDS), each job on its own DDS domain");
  embedded->excludes(distributed);
  sub->add_flag("--rerun-stale", o.rerun_stale,
                "run again the finished trials made by other code (another fingerprint) or from "
                "another resolved scenario; without it such trials stop the run");
  sub->add_flag("-q,--quiet", o.quiet, "no progress on stderr");
  return sub;
}

int run_experiment_command(const ExperimentOptions& o, const std::atomic<bool>& stop) {
  const ExperimentSpec spec = load_experiment(o.file);
  const fs::path out = o.out_dir.empty() ? fs::path("results") / spec.name : fs::path(o.out_dir);
  prepare_out_dir(spec, out);
  const std::vector<TrialSpec> all = enumerate_trials(spec);
  const std::vector<uint64_t> hashes = resolved_hashes(spec, all, out);
  FinishedTrials before = scan_trials(all, out, hashes);
  if (!before.stale.empty()) {
    if (!o.rerun_stale) throw std::runtime_error(stale_message(out, before));
    for (const auto& s : before.stale) before.pending.push_back(s.trial);
  }
  if (code_fingerprint().fingerprint == "unknown" && before.finished > 0 && !o.quiet)
    std::fprintf(stderr, "experiment %s: this binary was built without git (code fingerprint unknown): "
                 "the %zu finished trials cannot be told from another version's\n",
                 spec.name.c_str(), before.finished);
  const std::vector<TrialSpec>& pending = before.pending;
  std::map<std::string, uint64_t> hash_of;
  for (std::size_t i = 0; i < all.size(); ++i) hash_of[all[i].key] = hashes[i];

  const bool distributed = o.distributed && spec.kind == Kind::kSwarm;
  const int jobs = std::max(1, std::min<int>(o.jobs, static_cast<int>(std::max<std::size_t>(pending.size(), 1))));
  if (!o.quiet)
    std::fprintf(stderr, "experiment %s: %zu trials, %zu already in %s, %zu to run (%s, %d job%s)\n",
                 spec.name.c_str(), all.size(), all.size() - pending.size(), out.string().c_str(),
                 pending.size(), distributed ? "distributed" : "embedded", jobs, jobs == 1 ? "" : "s");
  ProgressBar progress(!o.quiet, all.size(), before.finished, before.censored);

  std::atomic<std::size_t> next{0};
  std::atomic<int> failed{0};
  auto worker = [&]() {
    for (;;) {
      if (stop) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= pending.size()) return;
      const TrialSpec& t = pending[i];
      const Condition& c = spec.conditions[t.condition];
      std::string run_json;
      try {
        if (spec.kind == Kind::kTheory) {
          run_json = run_theory_trial(spec, t);
        } else if (distributed) {
          // Each trial's `levyswarm run` takes a free domain of this host (and its lock, which
          // ends with it), so parallel jobs never share one.
          std::vector<std::string> args = {cli::bin_dir() + "/levyswarm", "run",
                                           scenario_for(spec, c, t.strategy, out).string(), "-q"};
          for (const auto& a : trial_overrides(spec, t).as_args()) args.push_back(a);
          fs::create_directories(out / "logs");
          const fs::path err_file = out / "logs" / (t.key + ".stderr");
          const int code = run_child(args, err_file, stop, run_json);
          if (stop) return;
          // An incomplete run (exit 4) still prints its line: trial_record names the reason.
          if ((code != bus::kExitOk && code != bus::kExitIncomplete) || run_json.empty())
            throw std::runtime_error("the distributed run exited with " + std::to_string(code) +
                                     " (its stderr: " + err_file.string() + ")");
          fs::remove(err_file);
        } else {
          const config::RunConfig run =
              config::resolve_run_config(scenario_for(spec, c, t.strategy, out).string(), trial_overrides(spec, t));
          sim::EmbeddedRunOptions eo;
          eo.stop_requested = &stop;
          const sim::RunResult r = sim::run_embedded(sim::make_trial(run), eo);
          if (stop) return;  // an interrupted trial is not a result
          run_json = sim::to_json_line(r);
        }
        const std::string record = trial_record(spec, t, run_json, hash_of.at(t.key));
        sim::write_file_atomically(trials_dir(out) / (t.key + ".json"), record);
        progress.finished(Json::parse(record).value("censored", false), false);
      } catch (const std::exception& e) {
        ++failed;
        progress.note("trial " + t.key + " failed: " + e.what());
        progress.finished(false, true);
      }
    }
  };
  std::vector<std::thread> threads;
  // A worker that cannot claim a domain throws out of its thread: catch it here instead.
  std::mutex error_mutex;
  std::string error;
  for (int j = 0; j < jobs; ++j)
    threads.emplace_back([&]() {
      try {
        worker();
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        error = e.what();
      }
    });
  for (auto& th : threads) th.join();
  progress.close();
  if (!error.empty()) throw std::runtime_error(error);
  if (stop) {
    if (!o.quiet)
      std::fprintf(stderr, "stopped: the finished trials are kept in %s; run the same command to go on\n",
                   out.string().c_str());
    return bus::kExitInterrupted;
  }
  if (failed > 0) {
    std::fprintf(stderr, "%d trial(s) failed; rerun the same command to retry them\n", failed.load());
    return bus::kExitFailure;
  }
  if (!o.quiet) std::fprintf(stderr, "done: %s (levyswarm report %s)\n", out.string().c_str(), out.string().c_str());
  return bus::kExitOk;
}

}  // namespace levyswarm::experiment
