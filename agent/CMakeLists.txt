# swarm-agent: the robot process.
add_library(swarm_agent src/agent_app.cpp src/body.cpp)
add_library(swarm::agent ALIAS swarm_agent)
target_include_directories(swarm_agent PUBLIC include)
target_compile_features(swarm_agent PUBLIC cxx_std_20)
target_link_libraries(swarm_agent PUBLIC swarm::dds PRIVATE swarm::app swarm::config swarm::sim spdlog::spdlog swarm::warnings)

add_executable(swarm-agent main.cpp)
target_link_libraries(swarm-agent PRIVATE swarm::agent swarm::app CLI11::CLI11 spdlog::spdlog swarm::warnings)
set_target_properties(swarm-agent PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
