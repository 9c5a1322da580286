#pragma once
/// The world's record of who has joined the run: ids given to agents that ask for one, ids claimed by
/// agents started with --id, which participant holds each id, and which of the expected ids are still
/// missing. Pure: no DDS, no clock (who is on the domain comes in as a dds::Presence).

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "swarm/dds/sample_check.hpp"

namespace swarm::world {

/// One join answered: the agent process `token`, speaking through `participant`, is robot `id`.
struct Grant {
    std::string token;
    std::uint32_t id = 0;
    dds::SenderKey participant{};
};

/// What a robot's agent last said, in its join request, of the robots that start within its d_max and of
/// the monitor: the run starts once every robot hears all of its own and, with --await-monitor, is heard by
/// the monitor (docs/dds.md, Assembly).
struct StartHearingReport {
    std::int32_t neighbours = -1;  ///< -1: the agent does not know its start yet
    std::uint32_t heard = 0;
    bool heardByMonitor = false;  ///< the monitor matches the agent's telemetry and every-beacon writers
    bool hearsAll() const { return neighbours >= 0 && heard >= static_cast<std::uint32_t>(neighbours); }
    bool ready(bool monitorMustHear) const { return hearsAll() && (heardByMonitor || !monitorMustHear); }
};

/// A join that claims an id another participant holds and is still on the domain with.
struct Held {
    std::uint32_t id = 0;
    dds::SenderKey holder{};
};

/// A join that asks for no robot in particular when every one of the run's `robots` is held: a run has
/// exactly the robots its scenario names, and such a join is refused (it was given robot `robots`, an extra
/// robot whose beacons were believed, before).
struct NoneFree {
    std::uint32_t robots = 0;
};

/// A robot id belongs to the participant it was granted to for as long as that participant is on the
/// domain. A join that claims it meanwhile, by asking for the id or by replaying the holder's token (join
/// requests are readable by every participant), waits, and is granted once the holder has gone: an agent
/// started again with its old id takes its robot back, a foreign participant cannot take a live one over
/// (docs/dds.md, "Bad data from the network").
class JoinBook {
  public:
    using Answer = std::variant<Grant, Held, NoneFree>;

    JoinBook() = default;
    /// The book of a world resumed from its state (world_state.hpp): these joins were answered already.
    explicit JoinBook(const std::vector<Grant>& granted);

    /// A join request from the agent process `token`, sent by `from`: the id it was given before if it
    /// asks again, else `requestedId` >= 0 claims that id and -1 asks for the lowest free one, which must
    /// be below `robots` when the run's count is known (NoneFree otherwise). Held: the request waits
    /// (grantFreed() answers it later).
    Answer ask(std::int32_t requestedId, const std::string& token, const dds::SenderKey& from,
               const dds::Presence& presence, std::optional<std::uint32_t> robots = std::nullopt);
    /// A request again from the process and participant that hold a robot (it tells how many of its start
    /// neighbours it hears): recorded, true. False for any other request, which ask() answers.
    bool update(const std::string& token, const dds::SenderKey& from, const StartHearingReport& report);
    /// The waiting requests whose id's holder has left the domain since, granted now, in the order they
    /// came (later ones for the same id wait on).
    std::vector<Grant> grantFreed(const dds::Presence& presence);

    /// Whether `sender` may speak for robot `id` (a deposit on the pheromone field): nullopt when the join in
    /// force for `id` is its; UnknownId when nobody has joined as `id`, Impersonation when another has.
    std::optional<dds::SampleFault> speaksFor(std::uint32_t id, const dds::SenderKey& sender) const;

    std::size_t joinedCount() const { return holders_.size(); }
    std::size_t waitingCount() const { return waiting_.size(); }
    /// The ids in 0..expected-1 that have not joined, in ascending order.
    std::vector<std::uint32_t> missing(int expected) const;
    /// Every join in force: one per id.
    std::vector<Grant> granted() const;
    /// How many of the robots joined hear all of their start neighbours (and, if `monitorMustHear`, are
    /// heard by the monitor).
    std::size_t readyCount(bool monitorMustHear) const;
    /// "3 (hears 1 of 4), 7 (start not known yet), 9 (not heard by the monitor)" for the joined robots that
    /// are not (at most `limit`).
    std::string notReady(bool monitorMustHear, std::size_t limit = 20) const;

  private:
    struct Request {
        std::int32_t requestedId;
        std::string token;
        dds::SenderKey from;
    };
    std::uint32_t idFor(std::int32_t requestedId, const std::string& token);
    Grant grant(std::uint32_t id, const std::string& token, const dds::SenderKey& from);

    std::map<std::uint32_t, Grant> holders_;               ///< id -> the join in force
    std::map<std::uint32_t, StartHearingReport> hearing_;  ///< id -> what its holder last said
    std::map<std::string, std::uint32_t> idsByToken_;      ///< token -> id, for the joins in force
    std::deque<Request> waiting_;
    std::uint32_t nextFreeId_ = 0;
};

/// "a, b, c" (at most `limit` items, then "and N more").
std::string listOf(const std::vector<std::string>& items, std::size_t limit = 20);
/// "3, 17, 42" (at most `limit` ids, then "and N more").
std::string listIds(const std::vector<std::uint32_t>& ids, std::size_t limit = 20);

}  // namespace swarm::world
