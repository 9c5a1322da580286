# Placement and the area/failure schedule of a scenario: shared by the simulator, the world and the agent.
add_library(swarm_schedule src/process_groups.cpp src/schedule.cpp)
add_library(swarm::schedule ALIAS swarm_schedule)
target_include_directories(swarm_schedule PUBLIC include)
target_compile_features(swarm_schedule PUBLIC cxx_std_20)
target_link_libraries(swarm_schedule PUBLIC swarm::core swarm::config PRIVATE swarm::warnings)
