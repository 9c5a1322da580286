#pragma once
/// `swarm mailboxes`: this host's agent mailboxes (swarm run --mailboxes, docs/dds.md) and what each carried.

namespace swarm::launch {

/// Prints each mailbox on this host with the datagrams posted into it and those refused because it was full,
/// then a total line ("total: M mailboxes, P datagrams posted, R refused full"); exit code 0.
int runMailboxes();

}  // namespace swarm::launch
