# The `swarm` command line: main and the subcommands that are its own (sim, replay); run, impair and keys
# come from launch/, bench from bench/. The subcommands live in a library so that tests can call them.
add_library(swarm_commands src/replay_command.cpp src/sim_command.cpp)
add_library(swarm::commands ALIAS swarm_commands)
target_include_directories(swarm_commands PUBLIC include)
target_compile_features(swarm_commands PUBLIC cxx_std_20)
target_link_libraries(swarm_commands PUBLIC swarm::config swarm::record PRIVATE swarm::app swarm::render swarm::sim swarm::web swarm::warnings Threads::Threads)

add_executable(swarm main.cpp)
target_link_libraries(swarm PRIVATE swarm::commands swarm::launch swarm::bench swarm::dds_process CLI11::CLI11 swarm::warnings)
add_dependencies(swarm swarm-world swarm-agent swarm-monitor swarm-netdelay)
set_target_properties(swarm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
