#include "swarm/dds/security.hpp"

#include <filesystem>
#include <optional>
#include <sstream>

#include "swarm/dds/topics.hpp"

namespace swarm::dds {

namespace {

namespace fs = std::filesystem;

std::string inDir(const std::string& dir, const std::string& file) {
    return (fs::path(dir) / file).string();
}

/// Fast DDS takes only file:// with an absolute path (a relative one fails participant creation).
std::string fileUri(const std::string& path) {
    return "file://" + fs::absolute(path).string();
}

std::string domainRange(int domain) {
    return "<domains><id_range><min>" + std::to_string(domain) + "</min><max>" + std::to_string(domain) +
           "</max></id_range></domains>";
}

std::string topicList(const std::vector<std::string>& topics) {
    std::string out = "<topics>";
    for (const std::string& t : topics) {
        out += "<topic>" + t + "</topic>";
    }
    return out + "</topics>";
}

// Every beacon topic: each cell's (topics.hpp: swarm/beacon/cell_X_Y) and the one of all beacons.
constexpr const char* kEveryBeaconTopic = "swarm/beacon/*";
// The cells' beacon topics only: what an agent reads.
constexpr const char* kCellBeaconTopics = "swarm/beacon/cell_*";

}  // namespace

std::optional<Role> roleOf(const std::string& identity) {
    if (identity == "world") {
        return Role::World;
    }
    if (identity == "monitor") {
        return Role::Monitor;
    }
    if (identity == "agent") {  // the one identity every agent of a container swarm shares
        return Role::Agent;
    }
    if (identity.rfind("agent-", 0) == 0 && identity.size() > 6 &&
        identity.find_first_not_of("0123456789", 6) == std::string::npos) {
        return Role::Agent;
    }
    return std::nullopt;
}

std::string caCertificatePath(const std::string& dir) {
    return inDir(dir, "ca.pem");
}
std::string governancePath(const std::string& dir) {
    return inDir(dir, "governance.p7s");
}
std::string certificatePath(const std::string& dir, const std::string& identity) {
    return inDir(dir, identity + ".pem");
}
std::string privateKeyPath(const std::string& dir, const std::string& identity) {
    return inDir(dir, identity + ".key");
}
std::string permissionsPath(const std::string& dir, const std::string& identity) {
    return inDir(dir, identity + ".permissions.p7s");
}

std::string subjectName(const std::string& identity) {
    return "CN=" + identity + ",O=swarm-dvf";
}

std::string opensslSubject(const std::string& identity) {
    return "/O=swarm-dvf/CN=" + identity;
}

std::string governanceXml(int domain) {
    std::ostringstream x;
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
      << "  <domain_access_rules>\n    <domain_rule>\n      " << domainRange(domain) << "\n"
      << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
      << "      <enable_join_access_control>true</enable_join_access_control>\n"
      << "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
      << "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
      // Each topic's payload is encrypted on its own below; encrypting whole RTPS messages too would pay
      // for every beacon twice.
      << "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
      << "      <topic_access_rules>\n        <topic_rule>\n"
      << "          <topic_expression>*</topic_expression>\n"
      << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
      << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
      << "          <enable_read_access_control>true</enable_read_access_control>\n"
      << "          <enable_write_access_control>true</enable_write_access_control>\n"
      << "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
      << "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
      << "        </topic_rule>\n      </topic_access_rules>\n"
      << "    </domain_rule>\n  </domain_access_rules>\n</dds>\n";
    return x.str();
}

std::string permissionsXml(const std::string& identity, Role role, int domain) {
    std::vector<std::string> publish;
    std::vector<std::string> subscribe;
    switch (role) {
        case Role::World:
            publish = {kRunControlTopic, kAreaTileTopic, kAssignmentTopic};
            subscribe = {kJoinRequestTopic};
            break;
        case Role::Monitor:
            subscribe = {kRunControlTopic, kAreaTileTopic, kAssignmentTopic, kTelemetryTopic,
                         kAllBeaconsTopic};
            break;
        case Role::Agent:
            publish = {kEveryBeaconTopic, kTelemetryTopic, kJoinRequestTopic};
            subscribe = {kCellBeaconTopics, kRunControlTopic, kAreaTileTopic, kAssignmentTopic};
            break;
    }
    std::ostringstream x;
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n  <permissions>\n"
      << "    <grant name=\"" << identity << "\">\n"
      << "      <subject_name>" << subjectName(identity) << "</subject_name>\n"
      << "      <validity><not_before>2020-01-01T00:00:00</not_before>"
      << "<not_after>2120-01-01T00:00:00</not_after></validity>\n"
      << "      <allow_rule>\n        " << domainRange(domain) << "\n";
    if (!publish.empty()) {
        x << "        <publish>" << topicList(publish) << "</publish>\n";
    }
    if (!subscribe.empty()) {
        x << "        <subscribe>" << topicList(subscribe) << "</subscribe>\n";
    }
    x << "      </allow_rule>\n      <default>DENY</default>\n    </grant>\n  </permissions>\n</dds>\n";
    return x.str();
}

std::vector<std::pair<std::string, std::string>> securityProperties(const std::string& dir,
                                                                    const std::string& identity) {
    return {
        {"dds.sec.auth.plugin", "builtin.PKI-DH"},
        {"dds.sec.auth.builtin.PKI-DH.identity_ca", fileUri(caCertificatePath(dir))},
        {"dds.sec.auth.builtin.PKI-DH.identity_certificate", fileUri(certificatePath(dir, identity))},
        {"dds.sec.auth.builtin.PKI-DH.private_key", fileUri(privateKeyPath(dir, identity))},
        {"dds.sec.access.plugin", "builtin.Access-Permissions"},
        {"dds.sec.access.builtin.Access-Permissions.permissions_ca", fileUri(caCertificatePath(dir))},
        {"dds.sec.access.builtin.Access-Permissions.governance", fileUri(governancePath(dir))},
        {"dds.sec.access.builtin.Access-Permissions.permissions", fileUri(permissionsPath(dir, identity))},
        {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
    };
}

}  // namespace swarm::dds
