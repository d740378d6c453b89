#include "levyswarm/process/run_main.h"

#include <cstdio>
#include <exception>
#include <stdexcept>

#include "levyswarm/bus/exit_codes.h"
#include "levyswarm/config/loader.h"

namespace levyswarm::process {

int run_main(const std::string& who, const std::function<int()>& work) {
  auto say = [&who](const std::exception& e) { std::fprintf(stderr, "%s: %s\n", who.c_str(), e.what()); };
  try {
    return work();
  } catch (const bus::ExitError& e) {
    say(e);
    return e.code;
  } catch (const config::ConfigError& e) {
    say(e);
    return bus::kExitUsage;
  } catch (const std::invalid_argument& e) {
    say(e);
    return bus::kExitUsage;
  } catch (const std::exception& e) {
    say(e);
    return bus::kExitFailure;
  }
}

}  // namespace levyswarm::process
