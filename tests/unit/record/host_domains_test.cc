#include "host_domains.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace levyswarm::record {
namespace {

namespace fs = std::filesystem;

// A lock directory of the test's own, so that runs on this host do not count.
struct LockDir {
  fs::path dir = fs::temp_directory_path() / ("levyswarm_host_domains_test_" + std::to_string(::getpid()));
  LockDir() { fs::create_directories(dir); }
  ~LockDir() { fs::remove_all(dir); }
  int lock(int domain, int how) const {
    const int fd = ::open((dir / ("levyswarm-domain-" + std::to_string(domain) + ".lock")).c_str(),
                          O_CREAT | O_RDWR, 0666);
    EXPECT_EQ(::flock(fd, how | LOCK_NB), 0);
    return fd;
  }
};

TEST(HeldDomains, OnlyLockFilesThatSomeoneHoldsCount) {
  LockDir d;
  const int exclusive = d.lock(12, LOCK_EX);  // a run that picked a free domain
  const int shared = d.lock(40, LOCK_SH);     // a run given --domain 40
  ::close(d.lock(7, LOCK_EX));                // a run that has ended: its file stays, unlocked
  ::close(::open((d.dir / "levyswarm-domain-x.lock").c_str(), O_CREAT | O_RDWR, 0666));
  EXPECT_EQ(held_domains(d.dir.string()), (std::vector<int>{12, 40}));
  ::close(exclusive);
  EXPECT_EQ(held_domains(d.dir.string()), (std::vector<int>{40}));
  ::close(shared);
  EXPECT_TRUE(held_domains(d.dir.string()).empty());
  // The probe released what it locked: a run can still take the domain.
  const int again = d.lock(7, LOCK_EX);
  ::close(again);
}

TEST(ObservedDomain, TheOneHeldDomainElseAUsageErrorNamingThem) {
  EXPECT_EQ(observed_domain({23}, "view"), 23);
  EXPECT_THROW(observed_domain({}, "view"), std::invalid_argument);
  try {
    observed_domain({11, 57}, "levyswarm view");
    FAIL() << "two domains, no choice asked for";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("11, 57"), std::string::npos) << what;
    EXPECT_NE(what.find("--domain"), std::string::npos) << what;
  }
}

TEST(SettleObservedBus, AGivenDomainIsKeptAndSaidSo) {
  bus::BusOptions bo;
  bo.domain = 231;
  bo.discovery_server = "10.0.0.1:11811";
  const std::string line = settle_observed_bus(bo, "rec");
  EXPECT_EQ(bo.domain, 231);
  EXPECT_EQ(bo.discovery_server, "10.0.0.1:11811");
  EXPECT_NE(line.find("DDS domain 231 (given by --domain)"), std::string::npos) << line;
}

}  // namespace
}  // namespace levyswarm::record
