#include "levyswarm/bus/participant.h"
#include "levyswarm/bus/run_status.h"

#include <arpa/inet.h>
#include <netdb.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/utils/IPLocator.h>

#include "levyswarm/bus/security.h"

#ifndef LEVYSWARM_DEFAULT_DDS_PROFILES
#define LEVYSWARM_DEFAULT_DDS_PROFILES "config/dds_profiles.xml"
#endif

namespace levyswarm::bus {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

std::string resolve_profiles_file(const BusOptions& o) {
  if (!o.profiles_file.empty()) return o.profiles_file;
  if (const char* env = std::getenv("LEVYSWARM_DDS_PROFILES"); env && *env) return env;
  return LEVYSWARM_DEFAULT_DDS_PROFILES;
}

void parse_host_port(const std::string& text, std::string& host, int& port) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw BusError("discovery server '" + text + "': expected HOST:PORT");
  host = text.substr(0, colon);
  try {
    std::size_t used = 0;
    port = std::stoi(text.substr(colon + 1), &used);
    if (used != text.size() - colon - 1 || port <= 0 || port > 65535) throw std::exception();
  } catch (...) {
    throw BusError("discovery server '" + text + "': port must be a number in 1..65535");
  }
  if (host == "localhost") host = "127.0.0.1";
  in_addr addr{};
  if (inet_pton(AF_INET, host.c_str(), &addr) != 1) {
    // A name: resolve it once, here, so that a typo is a clear error rather than silence.
    addrinfo hints{};
    hints.ai_family = AF_INET;
    addrinfo* res = nullptr;
    if (getaddrinfo(host.c_str(), nullptr, &hints, &res) != 0 || !res)
      throw BusError("discovery server '" + text + "': cannot resolve host '" + host + "'");
    char buf[INET_ADDRSTRLEN];
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr, buf, sizeof buf);
    freeaddrinfo(res);
    host = buf;
  }
}

namespace {

// Profiles are loaded once per process, whatever number of participants it makes.
void load_profiles(const std::string& file) {
  static std::mutex mutex;
  static std::string loaded;
  std::lock_guard lock(mutex);
  // Fast DDS logs to stdout by default; stdout is for results (the world's JSON line).
  static const bool logs_to_stderr = [] {
    eprosima::fastdds::dds::Log::ClearConsumers();
    eprosima::fastdds::dds::Log::RegisterConsumer(
        std::make_unique<eprosima::fastdds::dds::StdoutErrConsumer>());
    return true;
  }();
  (void)logs_to_stderr;
  if (loaded == file) return;
  if (!std::filesystem::exists(file))
    throw BusError("DDS profiles file '" + file + "' not found (set LEVYSWARM_DDS_PROFILES)");
  if (dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) !=
      ReturnCode_t::RETCODE_OK)
    throw BusError("DDS profiles file '" + file + "' could not be loaded (invalid XML profile)");
  loaded = file;
}

Locator_t udp_locator(const std::string& host, int port) {
  Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(loc, host);
  loc.port = static_cast<uint32_t>(port);
  return loc;
}

eprosima::fastrtps::rtps::GuidPrefix_t server_prefix() {
  eprosima::fastrtps::rtps::GuidPrefix_t prefix;
  std::istringstream(eprosima::fastdds::rtps::DEFAULT_ROS2_SERVER_GUIDPREFIX) >> prefix;
  return prefix;
}

// The builtin plugins of DDS-Security 1.1 (PKI-DH, Access-Permissions, AES-GCM-GMAC): with them
// a participant authenticates every peer, obeys signed grants, and encrypts what governance says.
void enable_security(dds::DomainParticipantQos& qos, const EnclaveFiles& f) {
  auto& props = qos.properties().properties();
  auto set = [&props](const std::string& key, const std::string& value) {
    props.emplace_back(key, value);
  };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.identity_ca);
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.certificate);
  set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.private_key);
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.permissions_ca);
  set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
  set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

Participant::Participant(const BusOptions& options) { create(options, false, "", 0); }

std::unique_ptr<Participant> Participant::discovery_server(const BusOptions& options,
                                                           const std::string& host, int port) {
  std::unique_ptr<Participant> p(new Participant());
  p->create(options, true, host, port);
  return p;
}

void Participant::create(const BusOptions& o, bool server, const std::string& host, int port) {
  if (o.domain < 0 || o.domain > 232)
    throw BusError("domain " + std::to_string(o.domain) + " is out of range (allowed: 0..232)");
  name_ = o.name;
  const std::string file = resolve_profiles_file(o);
  load_profiles(file);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(o.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK)
    throw BusError("participant profile '" + o.participant_profile + "' is not in " + file);
  qos.name(o.name);
  if (o.run_hash != 0) qos.user_data().data_vec(run_user_data(o.run_hash));
  if (o.participant_id >= 0) qos.wire_protocol().participant_id = o.participant_id;
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  if (server) {
    discovery.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::SERVER;
    qos.wire_protocol().prefix = server_prefix();
    qos.wire_protocol().builtin.metatrafficUnicastLocatorList.clear();
    qos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(udp_locator(host, port));
  } else if (!o.discovery_server.empty()) {
    std::string server_host;
    int server_port = 0;
    parse_host_port(o.discovery_server, server_host, server_port);
    discovery.discoveryProtocol = o.super_client ? eprosima::fastrtps::rtps::DiscoveryProtocol_t::SUPER_CLIENT
                                                 : eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    eprosima::fastdds::rtps::RemoteServerAttributes remote;
    remote.guidPrefix = server_prefix();
    remote.metatrafficUnicastLocatorList.push_back(udp_locator(server_host, server_port));
    discovery.m_DiscoveryServers.push_back(remote);
  }
  if (const std::string dir = resolve_security_dir(o.security_dir); !dir.empty()) {
    // Fast DDS 2.9 authenticates only simple discovery: through a server, secure discovery
    // never completes and nothing is logged (docs/security.md).
    const char* env_server = std::getenv("ROS_DISCOVERY_SERVER");
    if (server || !o.discovery_server.empty() || (env_server && *env_server))
      throw BusError("security: Fast DDS 2.9 cannot secure discovery through a Discovery Server; "
                     "use multicast discovery (no --discovery-server, ROS_DISCOVERY_SERVER unset)");
    enable_security(qos, check_enclave(dir, o.name));
  }
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(o.domain), qos,
                                              o.discovery_listener, dds::StatusMask::none());
  if (!participant_)
    throw BusError("cannot create the DDS participant '" + o.name + "' on domain " +
                   std::to_string(o.domain) +
                   (o.participant_id >= 0 ? " with participant id " + std::to_string(o.participant_id) +
                                                " (is another process using it?)"
                                          : std::string()) +
                   (resolve_security_dir(o.security_dir).empty()
                        ? std::string()
                        : " (security on: Fast DDS refused the enclave's identity or permissions)"));
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw BusError("cannot create a DDS publisher or subscriber");
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* Participant::make_topic(const std::string& topic, dds::TypeSupport type) {
  if (participant_->find_type(type.get_type_name()).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
      throw BusError("cannot register type " + type.get_type_name());
  }
  dds::Topic* t = participant_->create_topic(topic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (!t) throw BusError("cannot create topic " + topic);
  topics_[topic] = t;
  return t;
}

dds::DataWriter* Participant::make_writer(dds::Topic* topic, const std::string& profile,
                                          dds::DataWriterListener* listener) {
  dds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw BusError("data_writer profile '" + profile + "' is not in the DDS profiles file");
  dds::DataWriter* w = publisher_->create_datawriter(topic, qos, listener);
  if (!w) throw BusError("cannot create a writer on " + topic->get_name());
  return w;
}

dds::DataReader* Participant::make_reader(dds::Topic* topic, const std::string& profile,
                                          dds::DataReaderListener* listener, dds::StatusMask mask) {
  dds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw BusError("data_reader profile '" + profile + "' is not in the DDS profiles file");
  dds::DataReader* r = subscriber_->create_datareader(topic, qos, listener, mask);
  if (!r) throw BusError("cannot create a reader on " + topic->get_name());
  return r;
}

}  // namespace levyswarm::bus
