#include "keys_command.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "levyswarm/bus/exit_codes.h"
#include "levyswarm/sim/atomic_file.h"
#include "levyswarm/bus/topics.h"
#include "levyswarm/process/process_flags.h"

extern char** environ;

namespace levyswarm::cli {

namespace fs = std::filesystem;

namespace {

// Every robot of a range, checked; "12" or "3-7".
std::vector<int32_t> robots_of(const std::string& name, const std::string& ids) {
  for (char c : ids)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '-'))
      throw std::invalid_argument("bad name '" + name + "'");
  try {
    auto v = process::parse_id_list(ids);
    if (v.empty() || v.size() > 10000) throw std::invalid_argument("");
    return v;
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("bad name '" + name +
                                "': expected agent_<id>, agent_<first>-<last> or bridge_<id>");
  }
}

// Runs the openssl command line; throws with its first line of error output on failure.
void openssl(const std::vector<std::string>& args) {
  std::vector<std::string> full = {"openssl"};
  full.insert(full.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : full) argv.push_back(a.data());
  argv.push_back(nullptr);
  char err_path[] = "/tmp/levyswarm-openssl-XXXXXX";
  const int err_fd = ::mkstemp(err_path);
  if (err_fd < 0) throw std::runtime_error("cannot create a temporary file for openssl");
  ::unlink(err_path);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, err_fd, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, "openssl", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    ::close(err_fd);
    throw std::runtime_error("cannot run openssl (install the openssl package)");
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
    char buf[512] = {0};
    ::lseek(err_fd, 0, SEEK_SET);
    const ssize_t got = ::read(err_fd, buf, sizeof buf - 1);
    ::close(err_fd);
    std::string line = got > 0 ? std::string(buf, static_cast<std::size_t>(got)) : "no output";
    line = line.substr(0, line.find('\n'));
    throw std::runtime_error("openssl " + args.front() + " failed: " + line);
  }
  ::close(err_fd);
}

std::string xml_topics(const std::vector<std::string>& topics) {
  std::string s;
  for (const auto& t : topics) s += "          <topic>" + t + "</topic>\n";
  return s;
}

void copy_over(const fs::path& from, const fs::path& to) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

}  // namespace

Grants grants_for(const std::string& name) {
  using namespace bus;
  Grants g;
  if (name == "world") {
    g.publish = {"rt/robot_*/sensors", kClockTopic, kGroundTruthTopic, kStatusTopic, kArenaTopic};
    g.subscribe = {"rt/robot_*/cmd_motion", kBeaconsTopic};
  } else if (name == "beacon") {
    g.publish = {kBeaconsTopic, kClaimAcksTopic};
    g.subscribe = {kClaimsTopic, kGroundTruthTopic, kClockTopic, kStatusTopic};
  } else if (name == "discovery_server") {
    // Relays discovery only; it reads and writes no topic.
  } else if (name.rfind("agent_", 0) == 0) {
    // A brain commands its own body and claims targets; it reads its own sensors, the acks
    // of claims and the run's status (which ends it), nothing else.
    for (int32_t id : robots_of(name, name.substr(6))) {
      g.publish.push_back(cmd_motion_topic(id));
      g.publish.push_back(robot_state_topic(id));  // its controller's mode, for viewers
      g.subscribe.push_back(sensors_topic(id));
    }
    g.publish.push_back(kClaimsTopic);
    g.subscribe.insert(g.subscribe.end(), {kClaimAcksTopic, kStatusTopic});
  } else if (name == "recorder" || name == "view" || name == "observer") {
    // Recorders and viewers read everything and write nothing.
    g.subscribe = {"*"};
  } else if (name == "replay") {
    // Republishes a recording: it can write every topic, commands included. Give this identity
    // only to a replay on a bus with no real robot.
    g.publish = {"*"};
  } else if (name.rfind("bridge_", 0) == 0) {
    // A real robot's body: the world's part for one robot.
    const auto ids = robots_of(name, name.substr(7));
    if (ids.size() != 1) throw std::invalid_argument("bad name '" + name + "': a bridge is one robot");
    g.publish = {sensors_topic(ids[0])};
    g.subscribe = {cmd_motion_topic(ids[0]), kClockTopic, kStatusTopic};
  } else {
    throw std::invalid_argument("unknown participant '" + name +
                                "': expected world, beacon, discovery_server, agent_<id>, "
                                "agent_<first>-<last>, bridge_<id>, recorder, view, observer or "
                                "replay");
  }
  return g;
}

std::string governance_xml() {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

std::string permissions_xml(const std::string& name, const Grants& g) {
  std::string rule;
  if (!g.publish.empty())
    rule += "        <publish>\n          <topics>\n" + xml_topics(g.publish) +
            "          </topics>\n        </publish>\n";
  if (!g.subscribe.empty())
    rule += "        <subscribe>\n          <topics>\n" + xml_topics(g.subscribe) +
            "          </topics>\n        </subscribe>\n";
  // The validity is fixed, not read from the clock: keys made on any day behave the same.
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")" + name + R"(">
      <subject_name>CN=)" + name + R"(</subject_name>
      <validity>
        <not_before>2020-01-01T00:00:00</not_before>
        <not_after>2045-01-01T00:00:00</not_after>
      </validity>
)" + "      <allow_rule>\n        <domains><id_range><min>0</min><max>232</max>"
                  "</id_range></domains>\n" + rule + "      </allow_rule>\n" +
         R"(      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
}

void keys_init(const std::string& dir) {
  const fs::path root(dir);
  const fs::path key = root / "private" / "ca.key.pem";
  const fs::path cert = root / "public" / "ca.cert.pem";
  if (fs::exists(key) || fs::exists(cert))
    throw std::runtime_error(dir + " already holds a CA (" + key.string() + ")");
  fs::create_directories(root / "private");
  fs::create_directories(root / "public");
  fs::create_directories(root / "enclaves");
  fs::permissions(root / "private", fs::perms::owner_all, fs::perm_options::replace);
  openssl({"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-out",
           key.string()});
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
  openssl({"req", "-x509", "-new", "-key", key.string(), "-out", cert.string(), "-days", "3650",
           "-sha256", "-subj", "/CN=levyswarm_ca"});
  // SROS2 names the identity and the permissions CA apart; here one CA is both.
  copy_over(cert, root / "public" / "identity_ca.cert.pem");
  copy_over(cert, root / "public" / "permissions_ca.cert.pem");
  const fs::path gov = root / "enclaves" / "governance.xml";
  sim::write_file_atomically(gov, governance_xml());
  openssl({"smime", "-sign", "-text", "-in", gov.string(), "-out",
           (root / "enclaves" / "governance.p7s").string(), "-signer", cert.string(), "-inkey",
           key.string()});
}

void keys_add(const std::string& dir, const std::string& name) {
  const Grants grants = grants_for(name);  // the name is checked before anything is written
  const fs::path root(dir);
  const fs::path ca_key = root / "private" / "ca.key.pem";
  const fs::path ca_cert = root / "public" / "ca.cert.pem";
  const fs::path gov = root / "enclaves" / "governance.p7s";
  for (const auto& p : {ca_key, ca_cert, gov})
    if (!fs::exists(p))
      throw std::runtime_error(p.string() + " is missing (make the keystore with levyswarm keys init " +
                               dir + ")");
  const fs::path e = root / "enclaves" / name;
  fs::create_directories(e);
  openssl({"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-out",
           (e / "key.pem").string()});
  fs::permissions(e / "key.pem", fs::perms::owner_read | fs::perms::owner_write,
                  fs::perm_options::replace);
  const fs::path csr = e / "cert.csr";
  openssl({"req", "-new", "-key", (e / "key.pem").string(), "-subj", "/CN=" + name, "-out",
           csr.string()});
  openssl({"x509", "-req", "-in", csr.string(), "-CA", ca_cert.string(), "-CAkey", ca_key.string(),
           "-CAcreateserial", "-CAserial", (root / "private" / "ca.srl").string(), "-days", "3650",
           "-sha256", "-out", (e / "cert.pem").string()});
  fs::remove(csr);
  copy_over(ca_cert, e / "identity_ca.cert.pem");
  copy_over(ca_cert, e / "permissions_ca.cert.pem");
  copy_over(gov, e / "governance.p7s");
  sim::write_file_atomically(e / "permissions.xml", permissions_xml(name, grants));
  openssl({"smime", "-sign", "-text", "-in", (e / "permissions.xml").string(), "-out",
           (e / "permissions.p7s").string(), "-signer", ca_cert.string(), "-inkey",
           ca_key.string()});
}

CLI::App* add_keys(CLI::App& app, KeysOptions& o) {
  CLI::App* keys = app.add_subcommand("keys", "DDS-Security keystore: a CA, identities and "
                                              "least-privilege permissions (docs/security.md)");
  keys->require_subcommand(1);
  CLI::App* init = keys->add_subcommand("init", "make a CA and the signed governance in DIR");
  init->add_option("dir", o.dir, "keystore folder")->required();
  CLI::App* add = keys->add_subcommand(
      "add", "an identity and signed permissions for each NAME: world, beacon, discovery_server, "
             "agent_<id>, agent_<first>-<last>, bridge_<id>");
  add->add_option("dir", o.dir, "keystore folder")->required();
  add->add_option("names", o.names, "participant names")->required();
  return keys;
}

int run_keys_command(const CLI::App& keys, const KeysOptions& o) {
  if (*keys.get_subcommand("init")) {
    keys_init(o.dir);
    std::fprintf(stderr, "levyswarm keys: CA and governance in %s\n",
                 fs::path(o.dir).lexically_normal().string().c_str());
  } else {
    for (const auto& name : o.names) grants_for(name);  // every name checked before any is made
    for (const auto& name : o.names) keys_add(o.dir, name);
    // Normalised: "keys/" gives keys/enclaves, not keys//enclaves.
    std::fprintf(stderr, "levyswarm keys: %zu enclave(s) added to %s\n", o.names.size(),
                 (fs::path(o.dir) / "enclaves").lexically_normal().string().c_str());
  }
  return bus::kExitOk;
}

}  // namespace levyswarm::cli
