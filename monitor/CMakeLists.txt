# swarm-monitor: metrics, liveness and the run record.
add_library(swarm_monitor src/checkpoint.cpp src/monitor_app.cpp src/monitor_dds_ports.cpp src/monitor_session.cpp src/node_links.cpp src/robot_tracks.cpp src/run_summary.cpp)
add_library(swarm::monitor ALIAS swarm_monitor)
target_include_directories(swarm_monitor PUBLIC include)
target_compile_features(swarm_monitor PUBLIC cxx_std_20)
target_link_libraries(swarm_monitor PUBLIC swarm::dds PRIVATE swarm::dds_process swarm::config swarm::record swarm::render swarm::web spdlog::spdlog swarm::warnings)

add_executable(swarm-monitor main.cpp)
target_link_libraries(swarm-monitor PRIVATE swarm::monitor swarm::dds_process CLI11::CLI11 spdlog::spdlog swarm::warnings)
set_target_properties(swarm-monitor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
