#pragma once
/// DDS Security for one run (docs/security.md): the files a participant's identity is made of, the
/// documents that say what it may do, and the participant properties that turn Fast DDS's built-in plugins
/// (PKI-DH authentication, Access-Permissions, AES-GCM-GMAC) on with them. Pure: text and paths only.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace swarm::dds {

/// What a process may do on the swarm's topics; its permissions grant exactly that.
enum class Role {
    World,    ///< writes run control, area tiles and assignments; reads join requests
    Monitor,  ///< reads every swarm topic, writes none
    Agent,    ///< writes beacons, telemetry and join requests; reads beacons and the world's state
};

/// The role of a participant by its name: "world", "monitor", "agent-N", and "agent" (shared by the agents
/// of a container swarm, `swarm keys`). Anything else has none.
std::optional<Role> roleOf(const std::string& identity);

/// Files of a run's security directory (the keys of `swarm run --secure`).
std::string caCertificatePath(const std::string& dir);
std::string governancePath(const std::string& dir);  ///< signed by the CA
std::string certificatePath(const std::string& dir, const std::string& identity);
std::string privateKeyPath(const std::string& dir, const std::string& identity);
std::string permissionsPath(const std::string& dir, const std::string& identity);  ///< signed by the CA

/// The certificate subject of `identity`, as the permissions name it (RFC 2253 order).
std::string subjectName(const std::string& identity);
/// openssl's -subj for the same subject.
std::string opensslSubject(const std::string& identity);

/// The governance document: on `domain`, no unauthenticated participant, discovery and liveliness
/// encrypted, and every topic's data and metadata encrypted (AES-GCM: encrypted and authenticated), with
/// read and write access control.
std::string governanceXml(int domain);
/// The permissions document of `identity` in `role` on `domain`: what the role may publish and subscribe,
/// every other topic denied.
std::string permissionsXml(const std::string& identity, Role role, int domain);

/// The participant properties (name, value) that make a participant `identity` with the files in `dir`.
std::vector<std::pair<std::string, std::string>> securityProperties(const std::string& dir,
                                                                    const std::string& identity);

}  // namespace swarm::dds
