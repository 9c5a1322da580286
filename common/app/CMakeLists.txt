# Process plumbing shared by every swarm-dvf program, with no DDS in it: stop signals, the run clock, the
# command line (its link and kernel impairment flags included), progress and console output.
add_library(swarm_app src/process.cpp src/progress.cpp src/session_clock.cpp src/tool.cpp src/console.cpp src/exit_code.cpp)
add_library(swarm::app ALIAS swarm_app)
target_include_directories(swarm_app PUBLIC include)
target_compile_features(swarm_app PUBLIC cxx_std_20)
target_link_libraries(swarm_app PUBLIC swarm::core swarm::record CLI11::CLI11 PRIVATE spdlog::spdlog swarm::warnings)
