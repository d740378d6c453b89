#pragma once
// One DDS participant per process, with QoS and transports from the XML profile in config/
// (config/dds_profiles.xml), an explicit participant id, and the discovery the user chose:
// multicast (default) or a Fast DDS Discovery Server.

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

namespace levyswarm::bus {

/// A bus error: what() is one line naming what failed.
class BusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BusOptions {
  int domain = 0;              ///< DDS domain id, 0..232; one per run keeps runs apart
  std::string name;            ///< participant name, e.g. "world" or "agent_3"
  int participant_id = -1;     ///< explicit RTPS participant id; -1 lets Fast DDS choose
  /// XML profiles file; empty: $LEVYSWARM_DDS_PROFILES, else the one in the source tree.
  std::string profiles_file;
  std::string participant_profile = "levyswarm";  ///< participant profile in that file
  /// "HOST:PORT" of a Discovery Server to use as a client; empty: $ROS_DISCOVERY_SERVER if set
  /// (Fast DDS reads it), else multicast discovery.
  std::string discovery_server;
  /// Told of every remote writer and reader discovered (a recorder's topic discovery); only
  /// discovery callbacks, no entity statuses. Must outlive the participant.
  eprosima::fastdds::dds::DomainParticipantListener* discovery_listener = nullptr;
  /// With a Discovery Server: be told of every endpoint, not only of those on this
  /// participant's own topics (what a recorder or viewer needs; Fast DDS's SUPER_CLIENT).
  bool super_client = false;
  /// DDS-Security keystore (levyswarm keys init); the enclave used is DIR/enclaves/<name>.
  /// Empty: $LEVYSWARM_SECURITY if set, else no security.
  std::string security_dir;
  /// The run this participant takes part in (config::run_hash), announced in its user data
  /// (bus::run_user_data) so that peers can tell another run's participant; 0: none.
  uint64_t run_hash = 0;
};

/// A reader's listener that hands each arrival to one function. Fast DDS calls it holding the
/// reader's lock, so the function may take the reader's samples under a lock of its own; a take
/// from any other thread must not hold that lock (a reader's lock waited for under it, while
/// the listener waits for it under the reader's: an agent hung so in CI).
class OnData : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Fn = std::function<void(eprosima::fastdds::dds::DataReader*)>;
  explicit OnData(Fn fn) : fn_(std::move(fn)) {}
  void on_data_available(eprosima::fastdds::dds::DataReader* r) override { fn_(r); }

 private:
  Fn fn_;
};

/// The XML profile file that BusOptions resolves to.
std::string resolve_profiles_file(const BusOptions& options);

/// Parses "HOST:PORT" (IPv4 address or "localhost"); throws BusError with the text.
void parse_host_port(const std::string& text, std::string& host, int& port);

class Participant {
 public:
  /// Creates the participant; throws BusError with one clear line.
  explicit Participant(const BusOptions& options);
  /// A Discovery Server participant listening on host:port (id 0 of ROS_DISCOVERY_SERVER).
  static std::unique_ptr<Participant> discovery_server(const BusOptions& options,
                                                        const std::string& host, int port);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// A writer on topic with the data_writer profile qos_profile.
  template <class PubSubType>
  eprosima::fastdds::dds::DataWriter* writer(const std::string& topic, const std::string& qos_profile,
                                             eprosima::fastdds::dds::DataWriterListener* listener = nullptr) {
    return make_writer(topic_for<PubSubType>(topic), qos_profile, listener);
  }

  /// A reader on topic with the data_reader profile qos_profile.
  template <class PubSubType>
  eprosima::fastdds::dds::DataReader* reader(
      const std::string& topic, const std::string& qos_profile,
      eprosima::fastdds::dds::DataReaderListener* listener = nullptr,
      eprosima::fastdds::dds::StatusMask mask = eprosima::fastdds::dds::StatusMask::all()) {
    return make_reader(topic_for<PubSubType>(topic), qos_profile, listener, mask);
  }

  /// A reader on topic whose arrivals go to on_data from the moment it exists: nothing comes
  /// before its listener, so nobody need take what came earlier (see OnData). on_data runs on
  /// Fast DDS threads until the participant is gone, and what it uses must outlive it.
  template <class PubSubType>
  eprosima::fastdds::dds::DataReader* subscribe(const std::string& topic, const std::string& qos_profile,
                                                OnData::Fn on_data) {
    listeners_.push_back(std::make_unique<OnData>(std::move(on_data)));
    return make_reader(topic_for<PubSubType>(topic), qos_profile, listeners_.back().get(),
                       eprosima::fastdds::dds::StatusMask::data_available());
  }

  /// The topic of that name and type, made on first use (for a reader or writer whose QoS is
  /// made by hand, as a test's peer with a QoS the profiles never give).
  template <class PubSubType>
  eprosima::fastdds::dds::Topic* topic(const std::string& name) {
    return topic_for<PubSubType>(name);
  }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  const std::string& name() const { return name_; }

 private:
  Participant() = default;
  void create(const BusOptions& options, bool server, const std::string& host, int port);

  template <class PubSubType>
  eprosima::fastdds::dds::Topic* topic_for(const std::string& topic) {
    auto it = topics_.find(topic);
    if (it != topics_.end()) return it->second;
    eprosima::fastdds::dds::TypeSupport type(new PubSubType());
    return make_topic(topic, type);
  }
  eprosima::fastdds::dds::Topic* make_topic(const std::string& topic,
                                            eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::DataWriter* make_writer(eprosima::fastdds::dds::Topic* topic,
                                                  const std::string& qos_profile,
                                                  eprosima::fastdds::dds::DataWriterListener* l);
  eprosima::fastdds::dds::DataReader* make_reader(eprosima::fastdds::dds::Topic* topic,
                                                  const std::string& qos_profile,
                                                  eprosima::fastdds::dds::DataReaderListener* l,
                                                  eprosima::fastdds::dds::StatusMask mask);

  std::string name_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::vector<std::unique_ptr<OnData>> listeners_;  // subscribe()'s; outlive the readers
};

}  // namespace levyswarm::bus
