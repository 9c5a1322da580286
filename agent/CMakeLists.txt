# swarm-agent: the robot process.
add_library(swarm_agent src/agent_app.cpp src/agent_dds_ports.cpp src/agent_session.cpp src/beacon_intake.cpp src/beacon_links.cpp src/body.cpp src/hosted_robot.cpp src/join_step.cpp src/start_hearing.cpp src/start_position.cpp
                        src/reports.cpp)
add_library(swarm::agent ALIAS swarm_agent)
target_include_directories(swarm_agent PUBLIC include)
target_compile_features(swarm_agent PUBLIC cxx_std_20)
target_link_libraries(swarm_agent PUBLIC swarm::dds swarm::config PRIVATE swarm::dds_process swarm::schedule spdlog::spdlog swarm::warnings)

add_executable(swarm-agent main.cpp)
target_link_libraries(swarm-agent PRIVATE swarm::agent swarm::dds_process CLI11::CLI11 spdlog::spdlog swarm::warnings)
set_target_properties(swarm-agent PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
