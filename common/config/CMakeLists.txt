# Scenario loading and validation (Protobuf text format). The public header is Protobuf-free.
protobuf_generate_cpp(SCENARIO_PROTO_SRCS SCENARIO_PROTO_HDRS scenario.proto)

add_library(swarm_config
  src/data_dir.cpp
  src/scenario.cpp
  ${SCENARIO_PROTO_SRCS}
)
add_library(swarm::config ALIAS swarm_config)
target_include_directories(swarm_config PUBLIC include PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_compile_features(swarm_config PUBLIC cxx_std_20)
target_compile_definitions(swarm_config PRIVATE SWARM_DEFAULT_DATA_DIR="${SWARM_DATA_DIR}")
target_link_libraries(swarm_config PUBLIC swarm::core PRIVATE protobuf::libprotobuf)
# Generated code is not ours to warn about; our own file gets the warnings.
set_source_files_properties(src/scenario.cpp src/data_dir.cpp PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wpedantic;-Wshadow")
