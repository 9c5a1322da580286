# RAII wrappers around Fast DDS entities, the run's network options, topic and profile names.
add_library(swarm_dds src/area_tiles.cpp src/node.cpp)
add_library(swarm::dds ALIAS swarm_dds)
target_include_directories(swarm_dds PUBLIC include)
target_compile_features(swarm_dds PUBLIC cxx_std_20)
target_compile_definitions(swarm_dds PUBLIC SWARM_DEFAULT_QOS_FILE="${CMAKE_CURRENT_SOURCE_DIR}/swarm_qos.xml")
target_link_libraries(swarm_dds PUBLIC swarm::core swarm::idl fastrtps fastcdr PRIVATE swarm::warnings)
