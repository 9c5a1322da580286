# Benchmarks print figures; they are not tests and assert nothing about time.
add_executable(swarm_bench_core core_throughput.cpp)
target_compile_definitions(swarm_bench_core PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(swarm_bench_core PRIVATE swarm::sim swarm::config swarm::warnings)
set_target_properties(swarm_bench_core PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
