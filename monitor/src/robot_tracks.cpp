#include "swarm/monitor/robot_tracks.hpp"

#include <algorithm>

namespace swarm::monitor {

using core::Vec2;

void RobotTracks::resumeFrom(const record::Frame& frame, long long nowNs) {
    tracks_.clear();
    for (const record::RobotState& r : frame.robots) {
        Track& t = tracks_[r.id];
        t.pos = r.pos;
        t.alive = r.alive;
        t.converged = r.converged;
        t.lastHeardNs = nowNs;
        t.heardSinceResume = !r.alive;
    }
}

void RobotTracks::listenAgain(long long nowNs) {
    for (auto& [id, t] : tracks_) {
        if (t.alive) {
            t.heardSinceResume = false;
            t.lastHeardNs = nowNs;
        }
    }
}

RobotTracks::News RobotTracks::hear(const HeardBeacon& beacon, long long nowNs) {
    if (failed_.count(beacon.id) > 0) {
        return News::FromFailed;
    }
    auto [it, fresh] = tracks_.try_emplace(beacon.id);
    Track& t = it->second;
    if (!fresh && beacon.stampNs <= t.stampNs) {
        return News::Duplicate;
    }
    News news = News::Joined;
    if (!fresh && t.alive && t.heardSinceResume) {
        noteSilence(beacon.id, nowNs - t.lastHeardNs, nowNs);
    }
    if (!fresh) {
        t.distance += beacon.seq == t.seq + 1 ? beacon.lastMove.norm() : (beacon.pos - t.pos).norm();
        news = t.alive ? News::Moved : News::Rejoined;
    }
    t.stampNs = beacon.stampNs;
    t.pos = beacon.pos;
    t.converged = beacon.converged;
    t.seq = beacon.seq;
    t.lastHeardNs = nowNs;
    t.alive = true;
    t.heardSinceResume = true;
    return news;
}

void RobotTracks::noteSilence(std::uint32_t id, long long ns, long long endedAtNs) {
    if (!longestSilence_ || ns > longestSilence_->ns) {
        longestSilence_ = LongestSilence{id, ns, endedAtNs};
    }
}

std::vector<std::uint32_t> RobotTracks::fail(const std::vector<std::uint32_t>& ids) {
    std::vector<std::uint32_t> lost;
    for (const std::uint32_t id : ids) {
        if (!failed_.insert(id).second) {
            continue;
        }
        if (auto it = tracks_.find(id); it == tracks_.end()) {
            lost.push_back(id);  // failed before the monitor heard it: lost now all the same
        } else if (it->second.alive) {
            it->second.alive = false;
            lost.push_back(id);
        }
    }
    return lost;
}

std::size_t RobotTracks::accountedFor() const {
    const auto known = [](const auto& entry) { return entry.second.heardSinceResume || !entry.second.alive; };
    return static_cast<std::size_t>(std::count_if(tracks_.begin(), tracks_.end(), known)) +
           static_cast<std::size_t>(std::count_if(failed_.begin(), failed_.end(),
                                                  [&](std::uint32_t id) { return !tracks_.count(id); }));
}

bool RobotTracks::rehearing() const {
    return !unheardSinceResume().empty();
}

std::vector<std::uint32_t> RobotTracks::unheardSinceResume() const {
    std::vector<std::uint32_t> unheard;
    for (const auto& [id, t] : tracks_) {
        if (t.alive && !t.heardSinceResume) {
            unheard.push_back(id);
        }
    }
    return unheard;
}

std::vector<Silenced> RobotTracks::silent(long long nowNs, long long silenceNs, long long rediscoveryNs) {
    std::vector<Silenced> lost;
    for (auto& [id, t] : tracks_) {
        if (t.alive && nowNs - t.lastHeardNs > (t.heardSinceResume ? silenceNs : rediscoveryNs)) {
            t.alive = false;
            lost.push_back({id, !t.heardSinceResume});
        }
    }
    return lost;
}

std::vector<std::uint32_t> RobotTracks::inRangeOf(std::uint32_t id, double rangeCells,
                                                  const std::vector<core::Partition>& partitions, int tick,
                                                  long long heardSinceNs) const {
    std::vector<std::uint32_t> inRange;
    const auto self = tracks_.find(id);
    if (self == tracks_.end()) {
        return inRange;
    }
    for (const auto& [other, t] : tracks_) {
        if (other != id && t.alive && t.lastHeardNs >= heardSinceNs &&
            (t.pos - self->second.pos).norm() <= rangeCells && !core::anyCuts(partitions, tick, id, other)) {
            inRange.push_back(other);
        }
    }
    return inRange;
}

SwarmSnapshot RobotTracks::snapshot(int tick, double distanceBefore) const {
    SwarmSnapshot s;
    s.totalDistance = distanceBefore;
    s.frame.tick = tick;
    for (const auto& [id, t] : tracks_) {
        s.totalDistance += t.distance;
        if (t.alive) {
            s.positions.push_back(t.pos);
            s.converged += t.converged ? 1 : 0;
        }
        s.frame.robots.push_back({id, t.pos, t.alive, t.converged});
    }
    return s;
}

std::vector<record::RobotPosition> RobotTracks::alivePositions() const {
    std::vector<record::RobotPosition> alive;
    for (const auto& [id, t] : tracks_) {
        if (t.alive) {
            alive.push_back({id, t.pos});
        }
    }
    return alive;
}

}  // namespace swarm::monitor
