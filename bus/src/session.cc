#include "levyswarm/bus/session.h"

namespace levyswarm::bus {

BusOptions Session::resolved(BusOptions o, const ParticipantIdentity& who, uint64_t run_hash, OtherRuns& filter) {
  if (o.name.empty()) o.name = who.name;
  if (o.participant_id < 0) o.participant_id = who.participant_id;
  o.run_hash = run_hash;
  if (!o.discovery_listener) o.discovery_listener = &filter;
  return o;
}

Session::Session(BusOptions options, const ParticipantIdentity& who, uint64_t run_hash, OtherRuns& filter)
    : filter_(filter),
      run_hash_(run_hash),
      options_(resolved(std::move(options), who, run_hash, filter)),
      participant_(options_) {}

}  // namespace levyswarm::bus
