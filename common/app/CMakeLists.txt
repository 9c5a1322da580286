# Process plumbing shared by world, agent and monitor: stop signals, run clock, the run's scenario.
add_library(swarm_app src/process.cpp src/progress.cpp src/run_scenario.cpp src/tool.cpp src/console.cpp src/exit_code.cpp)
add_library(swarm::app ALIAS swarm_app)
target_include_directories(swarm_app PUBLIC include)
target_compile_features(swarm_app PUBLIC cxx_std_20)
target_link_libraries(swarm_app PUBLIC swarm::dds swarm::record swarm::config CLI11::CLI11 PRIVATE spdlog::spdlog swarm::warnings)
