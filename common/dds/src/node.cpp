#include "swarm/dds/node.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <netdb.h>
#include <netinet/in.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <mutex>
#include <thread>

#include "mailbox_transport.hpp"
#include "swarm/dds/security.hpp"
#include "swarm/dds/topics.hpp"

namespace swarm::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

constexpr int kResolveAttempts = 5;

// UDP socket buffers: the 212 KB default overflows at about 100 agents (docs/dds.md).
constexpr std::uint32_t kSocketBufferBytes = 2 * 1024 * 1024;

struct ServerAddress {
    std::string host;
    std::uint32_t port = 0;
};

/// HOST:PORT with a port in 1..65535 and a host that is an IPv4 address or could be a DNS name.
std::optional<ServerAddress> parseServer(const std::string& text) {
    const auto colon = text.rfind(':');
    if (colon == std::string::npos || colon == 0) {
        return std::nullopt;
    }
    ServerAddress address{text.substr(0, colon), 0};
    const std::string port = text.substr(colon + 1);
    if (port.empty() || port.size() > 5 ||
        !std::all_of(port.begin(), port.end(), [](unsigned char c) { return std::isdigit(c) != 0; })) {
        return std::nullopt;
    }
    address.port = static_cast<std::uint32_t>(std::stoul(port));
    const bool hostChars = std::all_of(address.host.begin(), address.host.end(), [](unsigned char c) {
        return std::isalnum(c) != 0 || c == '-' || c == '.' || c == '_';
    });
    if (address.port < 1 || address.port > 65535 || !hostChars) {
        return std::nullopt;
    }
    return address;
}

/// The four bytes of a dotted IPv4 address; none for anything else.
std::optional<std::array<std::uint8_t, 4>> ipv4Address(const std::string& text) {
    in_addr parsed{};
    if (inet_pton(AF_INET, text.c_str(), &parsed) != 1) {
        return std::nullopt;
    }
    std::array<std::uint8_t, 4> bytes{};
    std::memcpy(bytes.data(), &parsed.s_addr, bytes.size());  // network order: the address as written
    return bytes;
}

/// The IPv4 address of `host` (itself when it is one; else what the resolver says, e.g. a Docker service's
/// name on its network).
core::Result<std::string> resolveIPv4(const std::string& host) {
    if (rtps::IPLocator::isIPv4(host)) {
        return host;
    }
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* found = nullptr;
    int code = EAI_AGAIN;
    // A resolver that says "try again" (a lost datagram) is asked again, a few times.
    for (int attempt = 0; attempt < kResolveAttempts && code == EAI_AGAIN; ++attempt) {
        if (attempt > 0) {
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
        }
        code = getaddrinfo(host.c_str(), nullptr, &hints, &found);
    }
    if (code != 0) {
        return core::Error{"cannot resolve " + host + ": " + gai_strerror(code)};
    }
    char text[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(found->ai_addr)->sin_addr, text, sizeof text);
    freeaddrinfo(found);
    return std::string(text);
}

/// The discovery servers as Fast DDS's client wants them: the i-th with the GUID prefix of server id i.
core::Result<std::vector<eprosima::fastdds::rtps::RemoteServerAttributes>> remoteServers(
    const std::vector<std::string>& servers) {
    std::vector<eprosima::fastdds::rtps::RemoteServerAttributes> remote;
    for (std::size_t id = 0; id < servers.size(); ++id) {
        const ServerAddress address = *parseServer(servers[id]);
        auto ip = resolveIPv4(address.host);
        if (!ip) {
            return core::Error{"discovery server \"" + servers[id] + "\": " + ip.error()};
        }
        eprosima::fastdds::rtps::RemoteServerAttributes server;
        eprosima::fastdds::rtps::get_server_client_default_guidPrefix(static_cast<int>(id),
                                                                      server.guidPrefix);
        rtps::Locator_t locator;
        rtps::IPLocator::setIPv4(locator, ip.value());
        locator.port = address.port;
        server.metatrafficUnicastLocatorList.push_back(locator);
        remote.push_back(server);
    }
    return remote;
}

/// Loads the XML profiles once per process, never a DEFAULT_FASTRTPS_PROFILES.xml lying in the
/// working directory (it would silently change QoS).
core::Status loadProfiles(const std::string& file) {
    static std::mutex mutex;
    static std::string loaded;
    std::lock_guard<std::mutex> lock(mutex);
    if (loaded == file) {
        return {};
    }
    ::setenv("SKIP_DEFAULT_XML_FILE", "1", 1);
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
        return core::Error{file + ": cannot load the DDS QoS profiles (missing file or invalid XML)"};
    }
    loaded = file;
    return {};
}

}  // namespace

std::optional<RunIdentity> runIdentity(const NetworkOptions& network) {
    if (!network.runId) {
        return std::nullopt;
    }
    return RunIdentity{*network.runId, !network.securityDir.has_value()};
}

core::Status validate(const NetworkOptions& options) {
    if (options.domain < 0 || options.domain > kMaxDomainId) {
        return core::Error{"DDS domain " + std::to_string(options.domain) + " is not allowed: use 0.." +
                           std::to_string(kMaxDomainId)};
    }
    if (options.discoveryServers.size() > kMaxDiscoveryServers) {
        return core::Error{"at most " + std::to_string(kMaxDiscoveryServers) + " discovery servers, not " +
                           std::to_string(options.discoveryServers.size())};
    }
    for (const std::string& server : options.discoveryServers) {
        if (!parseServer(server)) {
            return core::Error{
                "discovery server \"" + server +
                "\" is not allowed: give HOST:PORT, e.g. 127.0.0.1:11811 or discovery-0:11811"};
        }
    }
    if (!options.discoveryServers.empty() && options.transport == Transport::Shm) {
        return core::Error{"a discovery server is reached over UDP: use it with the udp transport"};
    }
    if (options.participantId && (*options.participantId < 0 || *options.participantId > 10000)) {
        return core::Error{"participant id " + std::to_string(*options.participantId) +
                           " is not allowed: use 0..10000"};
    }
    if (options.transport == Transport::Udp && options.interfaces.empty()) {
        return core::Error{"the udp transport needs at least one interface address"};
    }
    if (options.mailboxes != Mailboxes::None &&
        (options.transport != Transport::Udp || options.interfaces.size() != 1 ||
         !ipv4Address(options.interfaces.front()))) {
        return core::Error{
            "mailboxes carry UDP's user data on one host: use them with the udp transport and "
            "one IPv4 interface address"};
    }
    return {};
}

/// Records the participants discovery reports found, and gone (removed cleanly, or dropped when the lease
/// ran out).
class Node::PresenceListener : public fdds::DomainParticipantListener {
  public:
    void on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
        using Status = rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
        SenderKey key{};
        std::copy(info.info.m_guid.guidPrefix.value, info.info.m_guid.guidPrefix.value + key.size(),
                  key.begin());
        if (info.status == Status::DISCOVERED_PARTICIPANT) {
            presence.arrived(key);
        } else if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
            presence.left(key);
        }
    }
    Presence presence;
};

core::Result<std::unique_ptr<Node>> Node::create(const NetworkOptions& options, const std::string& name) {
    if (auto valid = validate(options); !valid) {
        return core::Error{valid.error()};
    }
    if (auto profiles = loadProfiles(options.qosFile); !profiles) {
        return core::Error{profiles.error()};
    }
    fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
    qos.name(name);
    // Exactly one data transport: with the built-in shared memory + UDP pair every sample is sent twice.
    qos.transport().use_builtin_transports = false;
    std::shared_ptr<MailboxHub> mailboxes;
    if (options.transport == Transport::Udp) {
        auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
        udp->interfaceWhiteList = options.interfaces;
        udp->sendBufferSize = kSocketBufferBytes;
        udp->receiveBufferSize = kSocketBufferBytes;
        if (options.mailboxes == Mailboxes::None) {
            qos.transport().user_transports.push_back(udp);
        } else {
            mailboxes = std::make_shared<MailboxHub>(*ipv4Address(options.interfaces.front()),
                                                     options.mailboxes == Mailboxes::PostAndOwn);
            qos.transport().user_transports.push_back(mailboxTransport(udp, mailboxes));
        }
        qos.transport().send_socket_buffer_size = kSocketBufferBytes;
        qos.transport().listen_socket_buffer_size = kSocketBufferBytes;
    } else {
        qos.transport().user_transports.push_back(
            std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    }
    if (options.participantId) {
        qos.wire_protocol().participant_id = *options.participantId;
    }
    if (options.guidPrefix) {
        std::copy(options.guidPrefix->begin(), options.guidPrefix->end(), qos.wire_protocol().prefix.value);
    }
    auto& discovery = qos.wire_protocol().builtin.discovery_config;
    // A dead process's participant is dropped after the lease; the monitor detects dead agents faster
    // through beacon deadlines, so this only bounds how long a dead participant is remembered.
    discovery.leaseDuration = {kLeaseSeconds, 0};
    discovery.leaseDuration_announcementperiod = {1, 0};
    if (!options.discoveryServers.empty()) {
        auto servers = remoteServers(options.discoveryServers);
        if (!servers) {
            return core::Error{servers.error()};
        }
        discovery.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
        for (auto& server : servers.value()) {
            discovery.m_DiscoveryServers.push_back(server);
        }
    }
    const std::string identity = options.securityIdentity.value_or(name);
    if (options.securityDir) {
        for (auto& [property, value] : securityProperties(*options.securityDir, identity)) {
            qos.properties().properties().emplace_back(property, value);
        }
    }
    auto listener = std::make_unique<PresenceListener>();
    // With no status in the mask the listener hears only discovery; data stays with each reader.
    fdds::DomainParticipant* participant = fdds::DomainParticipantFactory::get_instance()->create_participant(
        options.domain, qos, listener.get(), fdds::StatusMask::none());
    if (participant == nullptr) {
        // Fast DDS says nothing more; with security, a missing file or a certificate without a grant.
        return core::Error{"Fast DDS could not create participant \"" + name + "\" on domain " +
                           std::to_string(options.domain) +
                           (options.securityDir ? " (are " + certificatePath(*options.securityDir, identity) +
                                                      " and its permissions there, of this run's CA?)"
                                                : "")};
    }
    return std::unique_ptr<Node>(new Node(participant, std::move(listener), std::move(mailboxes)));
}

Node::Node(fdds::DomainParticipant* participant, std::unique_ptr<PresenceListener> listener,
           std::shared_ptr<MailboxHub> mailboxes)
    : presenceListener_(std::move(listener)), mailboxes_(std::move(mailboxes)), participant_(participant) {}

void Node::takeMailboxes() {
    if (mailboxes_) {
        mailboxes_->drain();
    }
}

const Presence& Node::presence() const {
    return presenceListener_->presence;
}

SenderKey Node::key() const {
    SenderKey key{};
    const auto& prefix = participant_->guid().guidPrefix.value;
    std::copy(prefix, prefix + key.size(), key.begin());
    return key;
}

Node::~Node() {
    if (mailboxes_) {
        mailboxes_->stop();  // no drain of its own while the participant goes
    }
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

core::Result<fdds::Topic*> Node::topic(const std::string& name, fdds::TypeSupport type) {
    if (const auto it = topics_.find(name); it != topics_.end()) {
        return it->second;
    }
    if (!isPortableTopicName(name)) {
        return core::Error{"topic name \"" + name + "\" is not one other DDS implementations accept"};
    }
    if (participant_->register_type(type) != ReturnCode_t::RETCODE_OK) {
        return core::Error{"cannot register type " + type.get_type_name()};
    }
    fdds::Topic* created = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (created == nullptr) {
        return core::Error{"cannot create topic " + name};
    }
    topics_[name] = created;
    return created;
}

fdds::Publisher* Node::publisher() {
    return participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
}

fdds::Subscriber* Node::subscriber() {
    return participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
}

core::Result<fdds::DataWriter*> Node::writer(fdds::Publisher* publisher, fdds::Topic* topic,
                                             const std::string& profile) {
    fdds::DataWriter* made = publisher->create_datawriter_with_profile(topic, profile);
    if (made == nullptr) {
        return core::Error{"cannot create a writer on " + topic->get_name() + " with profile " + profile};
    }
    return made;
}

core::Result<fdds::DataReader*> Node::reader(fdds::Subscriber* subscriber, fdds::Topic* topic,
                                             const std::string& profile) {
    fdds::DataReader* made = subscriber->create_datareader_with_profile(topic, profile);
    if (made == nullptr) {
        return core::Error{"cannot create a reader on " + topic->get_name() + " with profile " + profile};
    }
    return made;
}

void Node::remove(fdds::Publisher* publisher, fdds::DataWriter* writer) {
    publisher->delete_datawriter(writer);
}

void Node::remove(fdds::Subscriber* subscriber, fdds::DataReader* reader) {
    subscriber->delete_datareader(reader);
}

std::string beaconTopic(int cellX, int cellY) {
    const auto coordinate = [](int v) {
        return v < 0 ? "m" + std::to_string(-static_cast<long>(v)) : std::to_string(v);
    };
    return "swarm/beacon/cell_" + coordinate(cellX) + "_" + coordinate(cellY);
}

bool isPortableTopicName(const std::string& name) {
    const auto word = [](char c) {
        return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == '/';
    };
    if (name.empty() || !word(name.front())) {
        return false;
    }
    return std::all_of(name.begin(), name.end(),
                       [&](char c) { return word(c) || std::isdigit(static_cast<unsigned char>(c)); });
}

std::vector<std::string> neighbourhoodBeaconTopics(int cellX, int cellY) {
    std::vector<std::string> names;
    for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
            names.push_back(beaconTopic(cellX + dx, cellY + dy));
        }
    }
    return names;
}

std::pair<int, int> beaconCell(double x, double y, double cellSize) {
    return {static_cast<int>(std::floor(x / cellSize)), static_cast<int>(std::floor(y / cellSize))};
}

DataWait::DataWait(const std::vector<fdds::DataReader*>& readers) {
    for (fdds::DataReader* reader : readers) {
        fdds::StatusCondition& condition = reader->get_statuscondition();
        condition.set_enabled_statuses(fdds::StatusMask::data_available());
        waitSet_.attach_condition(condition);
        conditions_.push_back(&condition);
    }
}

DataWait::~DataWait() {
    for (fdds::StatusCondition* condition : conditions_) {
        waitSet_.detach_condition(*condition);
    }
}

void DataWait::waitFor(long long timeoutNs) {
    fdds::ConditionSeq triggered;
    waitSet_.wait(triggered,
                  eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(timeoutNs / 1'000'000'000),
                                                 static_cast<std::uint32_t>(timeoutNs % 1'000'000'000)));
}

int matchedReaders(eprosima::fastdds::dds::DataWriter* writer) {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    return writer->get_publication_matched_status(status) == ReturnCode_t::RETCODE_OK ? status.current_count
                                                                                      : 0;
}

SenderKey senderOf(const fdds::SampleInfo& info) {
    SenderKey key{};
    for (std::size_t i = 0; i < key.size(); ++i) {
        key[i] = info.publication_handle.value[i];
    }
    return key;
}

}  // namespace swarm::dds
