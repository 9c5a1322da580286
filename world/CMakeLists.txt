# swarm-world: the area, the run clock and the schedule.
add_library(swarm_world src/join_book.cpp src/pheromone_keeper.cpp src/world_app.cpp src/world_dds_ports.cpp src/world_parts.cpp
                        src/world_session.cpp src/world_state.cpp)
add_library(swarm::world ALIAS swarm_world)
target_include_directories(swarm_world PUBLIC include)
target_compile_features(swarm_world PUBLIC cxx_std_20)
target_link_libraries(swarm_world PUBLIC swarm::dds swarm::config PRIVATE swarm::dds_process swarm::schedule spdlog::spdlog swarm::warnings)

add_executable(swarm-world main.cpp)
target_link_libraries(swarm-world PRIVATE swarm::world swarm::dds_process CLI11::CLI11 spdlog::spdlog swarm::warnings)
set_target_properties(swarm-world PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
