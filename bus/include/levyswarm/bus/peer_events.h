#pragma once
// Remote participants joining and leaving, as discovery reports them, handed to one function:
// what a launcher counting its agents or an operator's log needs, without Fast DDS types.

#include <functional>
#include <string>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

namespace levyswarm::bus {

class Participant;

enum class PeerEvent { kJoined, kLeft, kDropped };

/// "joined", "left", "dropped (lease expired)".
const char* to_string(PeerEvent e);

/// A discovery listener that calls fn(participant name, event) for every remote participant's
/// join and leave (on a Fast DDS thread). Must outlive the participant it listens to.
class PeerEvents : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  using Fn = std::function<void(const std::string& name, PeerEvent event)>;
  explicit PeerEvents(Fn fn) : fn_(std::move(fn)) {}
  /// Listens to participant's discovery only (no entity statuses).
  void listen_to(Participant& participant);
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* p,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;

 private:
  Fn fn_;
};

}  // namespace levyswarm::bus
