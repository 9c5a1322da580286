#pragma once
/// The keys of one secured run (`swarm run --secure`, docs/security.md): a certificate authority made for
/// the run, a certificate and a private key per process, the governance and each process's permissions,
/// signed by that CA. Made with the openssl command line; the directory is 0700 and every file 0600.

#include <string>
#include <vector>

#include "swarm/core/result.hpp"

namespace swarm::cli {

/// Makes the keys of a run on `domain` in `dir` for `identities` (world, monitor, agent-N: dds::roleOf).
/// Fails with openssl's complaint (its output is in dir/openssl.log) or with a name that has no role.
core::Result<bool> makeSecurityKit(const std::string& dir, int domain,
                                   const std::vector<std::string>& identities);

/// One identity more in the keys of `dir` (a certificate from the same CA): for tests that need an
/// intruder with a real certificate.
core::Result<bool> addIdentity(const std::string& dir, int domain, const std::string& identity);

}  // namespace swarm::cli
