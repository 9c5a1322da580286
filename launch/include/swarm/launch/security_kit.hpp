#pragma once
/// The keys of one secured run (`swarm run --secure`, docs/security.md): a certificate authority made for
/// the run, a certificate and a private key per process, the governance and each process's permissions,
/// signed by that CA. Made with the openssl command line; the directory is 0700 and every file 0600.

#include <string>
#include <vector>

#include "swarm/core/result.hpp"

namespace swarm::launch {

/// Makes the keys of a run on `domain` in `dir` for `identities` (world, monitor, agent-N: dds::roleOf).
/// Fails with openssl's complaint (its output is in dir/openssl.log) or with a name that has no role.
core::Status makeSecurityKit(const std::string& dir, int domain, const std::vector<std::string>& identities);

/// One identity more in the keys of `dir` (a certificate from the same CA): for tests that need an
/// intruder with a real certificate.
core::Status addIdentity(const std::string& dir, int domain, const std::string& identity);

struct KeysOptions {
    std::string dir;
    int domain = 0;
    int agents = 0;  ///< also agent-0 .. agent-(agents-1), for agents started by hand with --id
};
/// `swarm keys`: the keys of a run whose processes are not started by `swarm run` (docker/compose.yml, or
/// by hand) on `domain`: the kit in DIR/ca, and DIR/world, DIR/monitor, DIR/agent with the CA's certificate,
/// the governance and only that kind of process's identities (the agents': the shared `agent`, and
/// agent-N). Refuses (exit 2) a folder that already holds keys.
int runKeys(const KeysOptions& options);

}  // namespace swarm::launch
