# `swarm bench`: the paper's tables re-run (simulated, and as processes where asked), their statistics and
# the paper's own figures to compare with.
add_library(swarm_bench
  src/bench_baselines.cpp
  src/bench_loss.cpp
  src/bench_noise.cpp
  src/bench_paper.cpp
  src/bench_runner.cpp
  src/paper_reference.cpp
  src/stats.cpp
)
add_library(swarm::bench ALIAS swarm_bench)
target_include_directories(swarm_bench PUBLIC include)
target_compile_features(swarm_bench PUBLIC cxx_std_20)
target_link_libraries(swarm_bench PUBLIC swarm::config swarm::record swarm::app swarm::render swarm::launch PRIVATE swarm::netlab swarm::sim swarm::warnings Threads::Threads)

# Benchmarks print figures; they are not tests and assert nothing about time.
if(SWARM_BUILD_BENCH)
  add_executable(swarm_bench_core core_throughput.cpp)
  target_compile_definitions(swarm_bench_core PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(swarm_bench_core PRIVATE swarm::sim swarm::config swarm::warnings)
  set_target_properties(swarm_bench_core PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

  # The machine's floor for the beacon pattern with plain UDP, printed beside the scale benchmark's figures.
  add_executable(swarm-fanout-floor fanout_floor.c)
  set_target_properties(swarm-fanout-floor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
