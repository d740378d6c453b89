#include "levyswarm/bus/peer_events.h"

#include "levyswarm/bus/participant.h"

namespace levyswarm::bus {

const char* to_string(PeerEvent e) {
  switch (e) {
    case PeerEvent::kJoined: return "joined";
    case PeerEvent::kLeft: return "left";
    case PeerEvent::kDropped: return "dropped (lease expired)";
  }
  return "?";
}

void PeerEvents::listen_to(Participant& participant) {
  participant.get()->set_listener(this, eprosima::fastdds::dds::StatusMask::none());
}

void PeerEvents::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                          eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
  switch (info.status) {
    case Info::DISCOVERED_PARTICIPANT: fn_(info.info.m_participantName.to_string(), PeerEvent::kJoined); break;
    case Info::REMOVED_PARTICIPANT: fn_(info.info.m_participantName.to_string(), PeerEvent::kLeft); break;
    case Info::DROPPED_PARTICIPANT: fn_(info.info.m_participantName.to_string(), PeerEvent::kDropped); break;
    default: break;
  }
}

}  // namespace levyswarm::bus
