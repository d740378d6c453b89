#pragma once
// The exit codes every levyswarm process uses (docs/exit-codes.md has the same table), so that
// a launcher, a script or CI can tell what went wrong without reading stderr.

#include <stdexcept>
#include <string>

namespace levyswarm::bus {

inline constexpr int kExitOk = 0;                ///< done; a run's result is complete
inline constexpr int kExitFailure = 1;           ///< a runtime error (bus, file, internal)
inline constexpr int kExitUsage = 2;             ///< bad command line, scenario or config file
inline constexpr int kExitDiscoveryFailed = 3;   ///< the discovery barrier timed out: nothing ran
inline constexpr int kExitIncomplete = 4;        ///< ran to the end, but `"complete": false`
inline constexpr int kExitRefused = 5;           ///< another run or configuration holds the bus
inline constexpr int kExitInterrupted = 130;     ///< SIGINT or SIGTERM (128 + SIGINT, as shells)


/// An error that names its own exit code; process::run_main returns the code and prints the
/// message. Other exceptions are mapped by type (run_main.h).
struct ExitError : std::runtime_error {
  ExitError(int exit_code, const std::string& what) : std::runtime_error(what), code(exit_code) {}
  int code;
};

}  // namespace levyswarm::bus
