# What a process of a distributed run shares on top of swarm::app: the flags that put it on the run's DDS
# network, the scenario as the world's run control carries it, and how long the run waits for its agents.
add_library(swarm_dds_process src/join_timeout.cpp src/run_scenario.cpp)
add_library(swarm::dds_process ALIAS swarm_dds_process)
target_include_directories(swarm_dds_process PUBLIC include)
target_compile_features(swarm_dds_process PUBLIC cxx_std_20)
target_link_libraries(swarm_dds_process PUBLIC swarm::app swarm::dds swarm::config PRIVATE swarm::warnings)
