#pragma once
// The one mapping from what a main's work throws to docs/exit-codes.md, for every levyswarm
// executable: each main parses its flags (command_line.h), then returns run_main(who, work).

#include <functional>
#include <string>

namespace levyswarm::process {

/// Runs work and returns its exit code. What it throws is one line "<who>: <what>" on stderr
/// and a code: bus::ExitError its own (Refused 5, DiscoveryFailed 3), config::ConfigError and
/// std::invalid_argument (bad input: a file, a list, an address) kExitUsage (2), any other
/// std::exception kExitFailure (1). who: e.g. "levyswarm-agent[robot 3]".
int run_main(const std::string& who, const std::function<int()>& work);

}  // namespace levyswarm::process
