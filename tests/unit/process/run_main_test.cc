#include "levyswarm/process/run_main.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "levyswarm/bus/exit_codes.h"
#include "levyswarm/bus/run_status.h"
#include "levyswarm/config/loader.h"

namespace levyswarm::process {
namespace {

int exit_of(const std::function<void()>& work, std::string& said) {
  testing::internal::CaptureStderr();
  const int code = run_main("levyswarm-test", [&] {
    work();
    return 42;
  });
  said = testing::internal::GetCapturedStderr();
  return code;
}

TEST(RunMain, ReturnsWhatTheWorkReturnsAndSaysNothing) {
  std::string said;
  EXPECT_EQ(exit_of([] {}, said), 42);
  EXPECT_EQ(said, "");
}

TEST(RunMain, MapsWhatIsThrownToTheDocumentedCodesInOneLine) {
  std::string said;
  EXPECT_EQ(exit_of([] { throw bus::Refused("another run holds domain 3"); }, said), bus::kExitRefused);
  EXPECT_EQ(said, "levyswarm-test: another run holds domain 3\n");
  EXPECT_EQ(exit_of([] { throw bus::ExitError(bus::kExitDiscoveryFailed, "robots 1, 2 missing"); }, said),
            bus::kExitDiscoveryFailed);
  EXPECT_EQ(said, "levyswarm-test: robots 1, 2 missing\n");
  EXPECT_EQ(exit_of([] { throw config::ConfigError("paper.yaml:3: robots: expected a number"); }, said),
            bus::kExitUsage);
  EXPECT_EQ(exit_of([] { throw std::invalid_argument("robot ids 'x': expected e.g. 3"); }, said), bus::kExitUsage);
  EXPECT_EQ(said, "levyswarm-test: robot ids 'x': expected e.g. 3\n");
  EXPECT_EQ(exit_of([] { throw std::runtime_error("cannot open the bus"); }, said), bus::kExitFailure);
  EXPECT_EQ(said, "levyswarm-test: cannot open the bus\n");
}

}  // namespace
}  // namespace levyswarm::process
