#pragma once
/// One DDS participant per process, owning every entity it creates (RAII): deleting the Node deletes
/// its publishers, subscribers, readers, writers and topics, then the participant, in that order.
/// The transport and discovery settings of the run are in NetworkOptions; the QoS of the endpoints
/// come from the XML profile file (common/dds/swarm_qos.xml).

#include <fastcdr/exceptions/Exception.h>

#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/result.hpp"
#include "swarm/dds/heard.hpp"
#include "swarm/dds/sample_check.hpp"

namespace swarm::dds {

enum class Transport { Shm, Udp };

/// UDP with mailboxes (docs/dds.md, "Mailboxes"): whether a process sends user data to the processes on its
/// host through their shared-memory mailboxes, and whether it has its own and empties them itself
/// (Node::takeMailboxes, an agent at each tick).
enum class Mailboxes { None, Post, PostAndOwn };

class MailboxHub;

/// The transport's name on command lines and in summary.json: "shm" or "udp".
inline const char* transportName(Transport transport) {
    return transport == Transport::Udp ? "udp" : "shm";
}

/// How a process joins the run's DDS network.
struct NetworkOptions {
    int domain = 0;  ///< 0..232; each run has its own
    Transport transport =
        Transport::Shm;  ///< exactly one data transport (never both: samples would go twice)
    /// "HOST:PORT" (an IPv4 address or a name DNS resolves) of each Fast DDS Discovery Server, the i-th
    /// being the server started with id i (`fast-discovery-server -i i`); empty: SIMPLE discovery.
    std::vector<std::string> discoveryServers;
    std::vector<std::string> interfaces{"127.0.0.1"};  ///< UDP: the only interfaces used
    std::string qosFile;                               ///< the XML profile file
    /// RTPS participant id (sets the ports: 7410 + 250 * domain + 2 * id). Automatic ids probe ports
    /// and give up after 100 tries, so runs of more than ~100 processes per host give explicit ids.
    std::optional<int> participantId;
    /// DDS Security (security.hpp): the run's keys; the participant authenticates as securityIdentity,
    /// or as its Node's name.
    std::optional<std::string> securityDir;
    /// The identity in securityDir to authenticate as (a container swarm's agents share "agent").
    std::optional<std::string> securityIdentity;
    /// The run this process belongs to (`--run-id`): the world's run control must carry it, and without DDS
    /// Security the world is known by its participant (dds::worldPrefix). None: the first to speak for the
    /// world is believed (dds::WorldSource).
    std::optional<std::string> runId;
    /// The participant's GUID prefix; none: Fast DDS makes one. The world sets it to its run's worldPrefix.
    std::optional<SenderKey> guidPrefix;
    /// UDP only, with exactly one interface; never with kernel impairment, which shared memory bypasses.
    Mailboxes mailboxes = Mailboxes::None;
};

/// What `network` tells a process of its run, for its StateIntake.
std::optional<RunIdentity> runIdentity(const NetworkOptions& network);

/// Participant ids at or above this use the ports of the next domain up (docs/dds.md).
inline constexpr int kParticipantIdsPerDomain = 120;

/// Discovery servers a participant may list (their ids, 0.., fit the GUID prefix's one byte).
inline constexpr std::size_t kMaxDiscoveryServers = 16;

/// Largest DDS domain id accepted; Fast DDS 2.9 exits the process for ids >= 233.
inline constexpr int kMaxDomainId = 232;

/// Checks options before anything is created: domain range, server address, transport combination.
core::Status validate(const NetworkOptions& options);

/// The type support fastddsgen generated, except that a payload the CDR decoder throws on (a bad
/// encapsulation, a boolean that is neither 0 nor 1) is a sample that does not decode, which Fast DDS drops,
/// rather than an exception out of take() that ends the process: the generated deserialize() catches only
/// running out of buffer. Any participant can send such a payload (found by bench/fuzz.sh, area_tiles).
template <typename PubSubType>
class Decoding : public PubSubType {
  public:
    bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
        try {
            return PubSubType::deserialize(payload, data);
        } catch (const eprosima::fastcdr::exception::Exception&) {
            return false;
        }
    }
};

/// How long a participant that stopped announcing itself (a killed process) is still taken for present.
inline constexpr int kLeaseSeconds = 5;

class Node {
  public:
    /// Creates the participant `name`. Fails with a message (bad options, unreadable QoS file, or a
    /// participant Fast DDS refused to create).
    static core::Result<std::unique_ptr<Node>> create(const NetworkOptions& options, const std::string& name);
    ~Node();
    Node(const Node&) = delete;
    Node& operator=(const Node&) = delete;

    eprosima::fastdds::dds::Publisher* publisher();
    eprosima::fastdds::dds::Subscriber* subscriber();

    /// A writer on the topic `topicName` of type PubSubType (a fastddsgen PubSubType, registered on first
    /// use) with the XML profile `profile`; fails with a message naming the topic and the profile.
    template <typename PubSubType>
    core::Result<eprosima::fastdds::dds::DataWriter*> writerOn(eprosima::fastdds::dds::Publisher* publisher,
                                                               const std::string& topicName,
                                                               const std::string& profile) {
        auto made = topic<PubSubType>(topicName);
        if (!made) {
            return core::Error{made.error()};
        }
        return writer(publisher, made.value(), profile);
    }
    /// The same for a reader.
    template <typename PubSubType>
    core::Result<eprosima::fastdds::dds::DataReader*> readerOn(eprosima::fastdds::dds::Subscriber* subscriber,
                                                               const std::string& topicName,
                                                               const std::string& profile) {
        auto made = topic<PubSubType>(topicName);
        if (!made) {
            return core::Error{made.error()};
        }
        return reader(subscriber, made.value(), profile);
    }

    /// Deletes a writer or reader made by writerOn()/readerOn() before the Node ends (the Node deletes the
    /// rest).
    void remove(eprosima::fastdds::dds::Publisher* publisher, eprosima::fastdds::dds::DataWriter* writer);
    void remove(eprosima::fastdds::dds::Subscriber* subscriber, eprosima::fastdds::dds::DataReader* reader);

    eprosima::fastdds::dds::DomainParticipant* participant() { return participant_; }
    /// Who discovery has found on the domain, and who has left it, since this Node began.
    const Presence& presence() const;
    /// This participant's GUID prefix: what its samples' senders are known by (senderOf()).
    SenderKey key() const;
    /// Hands what waits in this process's mailboxes (Mailboxes::PostAndOwn) to its readers, in this thread;
    /// nothing without mailboxes.
    void takeMailboxes();

  private:
    class PresenceListener;
    Node(eprosima::fastdds::dds::DomainParticipant* participant, std::unique_ptr<PresenceListener> listener,
         std::shared_ptr<MailboxHub> mailboxes);
    template <typename PubSubType>
    core::Result<eprosima::fastdds::dds::Topic*> topic(const std::string& name) {
        return topic(name, eprosima::fastdds::dds::TypeSupport(new Decoding<PubSubType>()));
    }
    core::Result<eprosima::fastdds::dds::Topic*> topic(const std::string& name,
                                                       eprosima::fastdds::dds::TypeSupport type);
    core::Result<eprosima::fastdds::dds::DataWriter*> writer(eprosima::fastdds::dds::Publisher* publisher,
                                                             eprosima::fastdds::dds::Topic* topic,
                                                             const std::string& profile);
    core::Result<eprosima::fastdds::dds::DataReader*> reader(eprosima::fastdds::dds::Subscriber* subscriber,
                                                             eprosima::fastdds::dds::Topic* topic,
                                                             const std::string& profile);

    // Declared first: the listener and the mailboxes outlive the participant (~Node deletes the participant).
    std::unique_ptr<PresenceListener> presenceListener_;
    std::shared_ptr<MailboxHub> mailboxes_;
    eprosima::fastdds::dds::DomainParticipant* participant_;
    std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

/// Endpoints made one after another and checked once: each one made passes through, a failure becomes
/// nullptr and the first failure is what status() says.
class EndpointBatch {
  public:
    template <typename Endpoint>
    Endpoint* operator()(core::Result<Endpoint*> made) {
        if (made) {
            return made.value();
        }
        if (status_.ok()) {
            status_ = core::Error{made.error()};
        }
        return nullptr;
    }
    const core::Status& status() const { return status_; }

  private:
    core::Status status_;
};

/// How many readers `writer` is matched with now (0 when the middleware cannot say).
int matchedReaders(eprosima::fastdds::dds::DataWriter* writer);

/// The participant a sample came from: its writer's GUID prefix.
SenderKey senderOf(const eprosima::fastdds::dds::SampleInfo& info);

/// Takes every available sample of `reader`, calling visit(sample, info) for each valid one.
template <typename T, typename Visit>
void takeAll(eprosima::fastdds::dds::DataReader* reader, Visit&& visit) {
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) {
            visit(sample, info);
        }
    }
}

/// Writes `message` on `writer` (nothing when it is nullptr: an endpoint not made).
template <typename Message>
void writeTo(eprosima::fastdds::dds::DataWriter* writer, const Message& message) {
    if (writer != nullptr) {
        writer->write(const_cast<Message*>(&message));  // Fast DDS 2.9 takes a void*; it only reads
    }
}

/// Every available sample of `reader` (none when it is nullptr: an endpoint not made), with its sender and
/// when it arrived.
template <typename T>
std::vector<Heard<T>> takeHeard(eprosima::fastdds::dds::DataReader* reader) {
    std::vector<Heard<T>> heard;
    if (reader != nullptr) {
        takeAll<T>(reader, [&](const T& sample, const eprosima::fastdds::dds::SampleInfo& info) {
            heard.push_back({sample, senderOf(info), info.reception_timestamp.to_ns()});
        });
    }
    return heard;
}

/// Waits for data on a set of readers (a DDS WaitSet on their DATA_AVAILABLE status): a process that
/// waits for state wakes when it arrives instead of polling. At 200 waiting agents, polling every 10 ms
/// cost about a third of the host's CPU (docs/dds.md, Scale).
class DataWait {
  public:
    explicit DataWait(const std::vector<eprosima::fastdds::dds::DataReader*>& readers);
    ~DataWait();
    DataWait(const DataWait&) = delete;
    DataWait& operator=(const DataWait&) = delete;

    /// Returns when one of the readers has unread data, or after `timeoutNs`.
    void waitFor(long long timeoutNs);

  private:
    eprosima::fastdds::dds::WaitSet waitSet_;
    std::vector<eprosima::fastdds::dds::StatusCondition*> conditions_;
};

}  // namespace swarm::dds
