# RAII wrappers around Fast DDS entities, the run's network options, topic and profile names.
add_library(swarm_dds src/area_tiles.cpp src/beacon_deadline.cpp src/mailbox.cpp src/mailbox_transport.cpp src/pheromone_tiles.cpp src/rediscovery.cpp src/sample_check.cpp src/node.cpp src/security.cpp src/state_intake.cpp src/state_readers.cpp)
add_library(swarm::dds ALIAS swarm_dds)
target_include_directories(swarm_dds PUBLIC include)
target_compile_features(swarm_dds PUBLIC cxx_std_20)
target_compile_definitions(swarm_dds PUBLIC SWARM_DEFAULT_QOS_FILE="${CMAKE_CURRENT_SOURCE_DIR}/swarm_qos.xml")
target_link_libraries(swarm_dds PUBLIC swarm::core swarm::idl fastrtps fastcdr PRIVATE spdlog::spdlog swarm::warnings)

# Linked as an object file into every executable that uses swarm::dds (nothing references it by name,
# so from inside the static library the linker would leave it out): src/thread_id_cache.cpp says why.
add_library(swarm_dds_thread_id_cache OBJECT src/thread_id_cache.cpp)
target_link_libraries(swarm_dds_thread_id_cache PRIVATE swarm::warnings)
target_sources(swarm_dds INTERFACE $<TARGET_OBJECTS:swarm_dds_thread_id_cache>)
