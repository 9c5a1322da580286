#include "swarm/agent/join_step.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::agent {

long long RejoinPatience::ns(std::size_t peers) const {
    const double seconds =
        (baseSeconds + kSecondsPerAgent * static_cast<double>(peers)) * std::pow(2.0, attempt - 1);
    return static_cast<long long>(seconds * 1e9);
}

MonitorWatch::Verdict MonitorWatch::observe(long long nowNs, bool telemetryMatched, bool beaconsMatched) {
    telemetryHeard_ = telemetryHeard_ || telemetryMatched;
    beaconsHeard_ = beaconsHeard_ || beaconsMatched;
    if (telemetryHeard_ && beaconsHeard_) {
        return Verdict::Heard;
    }
    if (nowNs < giveUpNs_) {
        return Verdict::Wait;
    }
    if (!telemetryHeard_ && !beaconsHeard_) {
        return Verdict::JoinAgain;
    }
    giveUpNs_ = nowNs + patienceNs_;
    return telemetryHeard_ ? Verdict::MakeBeaconsAgain : Verdict::MakeTelemetryAgain;
}

ParticipantMove::Step ParticipantMove::observe(long long nowNs, bool newHearsWorld, bool oldStillSeen,
                                               bool granted) {
    const long long inPhase = nowNs - sinceNs_;
    switch (phase_) {
        case Phase::Beside:
            if (!newHearsWorld) {
                if (inPhase < kHearWorldWaitNs) {
                    return Step::Wait;
                }
                phase_ = Phase::Over;
                return Step::GiveUp;
            }
            phase_ = Phase::Dropped;
            sinceNs_ = nowNs;
            silentSinceNs_ = nowNs;
            return Step::DropOld;
        case Phase::Dropped:
            if (oldStillSeen && inPhase < kLeaveWaitNs) {
                return Step::Wait;
            }
            phase_ = Phase::Asked;
            sinceNs_ = nowNs;
            return Step::AskAgain;
        case Phase::Asked:
            if (!granted) {
                return Step::Wait;
            }
            phase_ = Phase::Over;
            return Step::Done;
        case Phase::Over:
            return Step::Done;
    }
    return Step::Wait;
}

msg::JoinRequest JoinStep::request(std::int32_t startNeighbours, std::uint32_t heard,
                                   bool heardByMonitor) const {
    msg::JoinRequest join;
    join.token(token_);
    join.requested_id(id_ ? static_cast<std::int32_t>(*id_) : -1);
    join.start_neighbours(startNeighbours);
    join.start_neighbours_heard(heard);
    join.heard_by_monitor(heardByMonitor);
    return join;
}

void JoinStep::assigned(const std::vector<msg::Assignment>& believed) {
    for (const msg::Assignment& a : believed) {
        if (a.token() == token_) {
            id_ = a.agent_id();
        }
    }
}

JoinStep::State JoinStep::state(const std::optional<msg::RunControl>& control, bool mapComplete,
                                long long nowNs, std::size_t discovered) const {
    if (control && control->state() == msg::RunState::STOPPED) {
        return State::RunOver;
    }
    if (control && mapComplete && id_) {
        return State::Ready;
    }
    const std::size_t peers = control ? std::max<std::size_t>(control->agents(), discovered) : discovered;
    return patience_ && nowNs - sinceNs_ > patience_->ns(peers) ? State::GiveUp : State::Waiting;
}

}  // namespace swarm::agent
