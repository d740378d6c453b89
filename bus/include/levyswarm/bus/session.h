#pragma once
// One process's part in a run on the bus: the participant, named and numbered by its role
// (identity_of), announcing the run's hash in its user data (run_user_data), with the filter that
// knows every participant of another run as its discovery listener; typed writers; the run's
// status judged against this process's configuration. Every node (world, beacon, agent,
// bridge) joins a run through one, so none formats or parses another's identity by hand.

#include <cstdint>
#include <string>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "levyswarm/bus/participant.h"
#include "levyswarm/bus/run_status.h"
#include "levyswarm/bus/topics.h"

namespace levyswarm::bus {

/// A writer of one message type: what it writes is checked by the compiler.
template <class PubSubType>
class Publisher {
 public:
  using Message = typename PubSubType::type;
  Publisher() = default;
  explicit Publisher(eprosima::fastdds::dds::DataWriter* writer) : writer_(writer) {}
  /// False if Fast DDS refused the sample (a full history, a deleted writer).
  bool write(const Message& m) const { return writer_->write(const_cast<Message*>(&m)); }
  /// Readers matched now.
  int matched_readers() const {
    eprosima::fastdds::dds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }
  eprosima::fastdds::dds::DataWriter* get() const { return writer_; }

 private:
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

class Session {
 public:
  /// Joins the run whose configuration hashes to run_hash as who (used where options names no
  /// participant and gives no id). filter, the participant's discovery listener, and whatever
  /// the session's readers call must outlive the session. Throws BusError with one line.
  Session(BusOptions options, const ParticipantIdentity& who, uint64_t run_hash, OtherRuns& filter);

  template <class PubSubType>
  Publisher<PubSubType> publish(const std::string& topic, const std::string& qos_profile) {
    return Publisher<PubSubType>(participant_.writer<PubSubType>(topic, qos_profile));
  }
  /// A reader whose arrivals go to on_data from its first moment (Participant::subscribe).
  template <class PubSubType>
  eprosima::fastdds::dds::DataReader* subscribe(const std::string& topic, const std::string& qos_profile,
                                                OnData::Fn on_data) {
    return participant_.subscribe<PubSubType>(topic, qos_profile, std::move(on_data));
  }
  /// Takes every sample waiting on reader (a reader of PubSubType's topic): fn(message) for each
  /// valid sample of this run, in order; another run's samples are dropped and their count
  /// returned. Call it from that reader's listener (Participant::subscribe), its only taker.
  template <class PubSubType, class Fn>
  uint64_t take(eprosima::fastdds::dds::DataReader* reader, Fn&& fn) {
    typename PubSubType::type m;
    eprosima::fastdds::dds::SampleInfo info;
    uint64_t other_run = 0;
    while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (filter_.from_other_run(info)) {
        ++other_run;
        continue;
      }
      fn(static_cast<const typename PubSubType::type&>(m));
    }
    return other_run;
  }
  /// Takes the status samples waiting on reader (rt/swarm/status) and judges them for this
  /// run (take_status); call it from that reader's listener only.
  StatusVerdict take_status(eprosima::fastdds::dds::DataReader& reader) {
    return bus::take_status(reader, run_hash_, own_run_seen_);
  }
  const BusOptions& options() const { return options_; }
  Participant& participant() { return participant_; }

 private:
  static BusOptions resolved(BusOptions options, const ParticipantIdentity& who, uint64_t run_hash,
                             OtherRuns& filter);

  OtherRuns& filter_;
  const uint64_t run_hash_;
  bool own_run_seen_ = false;  // this run's world was heard: another's status is another run's
  const BusOptions options_;
  Participant participant_;
};

}  // namespace levyswarm::bus
