# libFuzzer targets (bench/fuzz.sh configures a clang tree with -DSWARM_FUZZ=ON and
# -DSWARM_SANITIZE=fuzzer-no-link,address,undefined, so the libraries are instrumented for coverage too).
foreach(target scenario pgm area_tiles run_record)
  add_executable(${target}_fuzz ${target}_fuzz.cpp)
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(scenario_fuzz PRIVATE swarm::config swarm::sim swarm::warnings)
target_link_libraries(pgm_fuzz PRIVATE swarm::core swarm::warnings)
target_link_libraries(area_tiles_fuzz PRIVATE swarm::dds swarm::warnings)
target_link_libraries(run_record_fuzz PRIVATE swarm::record swarm::warnings)
