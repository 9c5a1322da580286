# The launcher: `swarm run` (the processes of a run started, watched, restarted and stopped), the domain
# lock, the choice of transport and discovery, a run's DDS Security keys, `swarm impair` and
# `swarm mailboxes`.
add_library(swarm_launch
  src/domain_lock.cpp
  src/impair.cpp
  src/mailboxes.cpp
  src/network_choice.cpp
  src/process_plan.cpp
  src/run_swarm.cpp
  src/run_watch.cpp
  src/security_kit.cpp
  src/supervisor.cpp
)
add_library(swarm::launch ALIAS swarm_launch)
target_include_directories(swarm_launch PUBLIC include)
target_compile_features(swarm_launch PUBLIC cxx_std_20)
target_link_libraries(swarm_launch PUBLIC swarm::config swarm::dds swarm::netlab swarm::record PRIVATE swarm::app swarm::dds_process swarm::schedule swarm::warnings Threads::Threads)
