# The `swarm` command line: subcommands live in a library so that tests can call them.
add_library(swarm_commands
  src/bench_loss.cpp
  src/bench_noise.cpp
  src/bench_baselines.cpp
  src/bench_paper.cpp
  src/bench_runner.cpp
  src/delay_line.cpp
  src/kernel_impairment.cpp
  src/netns_lab.cpp
  src/network_choice.cpp
  src/paper_reference.cpp
  src/replay_command.cpp
  src/run_command.cpp
  src/security_kit.cpp
  src/sim_command.cpp
  src/stats.cpp
  src/supervisor.cpp
)
add_library(swarm::commands ALIAS swarm_commands)
target_include_directories(swarm_commands PUBLIC include)
target_compile_features(swarm_commands PUBLIC cxx_std_20)
target_compile_definitions(swarm_commands PRIVATE SWARM_DEFAULT_DATA_DIR="${SWARM_DATA_DIR}")
target_link_libraries(swarm_commands PUBLIC swarm::config swarm::dds swarm::record swarm::render swarm::app PRIVATE swarm::sim swarm::web swarm::world swarm::warnings Threads::Threads)

add_executable(swarm main.cpp)
target_link_libraries(swarm PRIVATE swarm::commands swarm::app CLI11::CLI11 swarm::warnings)
add_dependencies(swarm swarm-world swarm-agent swarm-monitor swarm-netdelay)
set_target_properties(swarm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Kernel-level delay for `swarm run --netns` (NFQUEUE; this kernel has no tc netem).
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETFILTER_QUEUE REQUIRED IMPORTED_TARGET libnetfilter_queue)
add_executable(swarm-netdelay netdelay/main.cpp)
target_link_libraries(swarm-netdelay PRIVATE swarm::commands swarm::app PkgConfig::NETFILTER_QUEUE swarm::warnings)
set_target_properties(swarm-netdelay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
