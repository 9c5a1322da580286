# Run records: the run directory (docs/records.md), written at once or as the run goes.
add_library(swarm_record src/run_record.cpp src/run_journal.cpp)
add_library(swarm::record ALIAS swarm_record)
target_include_directories(swarm_record PUBLIC include)
target_compile_features(swarm_record PUBLIC cxx_std_20)
target_link_libraries(swarm_record PUBLIC swarm::core PRIVATE swarm::warnings)
