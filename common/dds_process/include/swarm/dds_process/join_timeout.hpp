#pragma once
/// How long a distributed run waits for its agents to join: the world's rule, which `swarm run` also
/// needs to give a secured run more (its agents start staggered).

namespace swarm::app {

/// How long the world waits for every expected agent before giving up: discovery takes longer the more
/// participants there are (docs/dds.md, Scale), so 20 s plus 0.1 s per agent.
double defaultJoinTimeoutSeconds(int agents);

}  // namespace swarm::app
