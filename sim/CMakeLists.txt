# The single-process deterministic simulator.
add_library(swarm_sim src/simulation.cpp)
add_library(swarm::sim ALIAS swarm_sim)
target_include_directories(swarm_sim PUBLIC include)
target_compile_features(swarm_sim PUBLIC cxx_std_20)
target_link_libraries(swarm_sim PUBLIC swarm::core swarm::config swarm::record swarm::schedule PRIVATE swarm::warnings)
