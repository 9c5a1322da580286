include(GoogleTest)

# Unit tests of the core, config, record, simulator and CLI layers: no DDS, no sleeps.
add_executable(swarm_unit_tests
  unit/area_grid_test.cpp
  unit/area_tiles_test.cpp
  unit/beacon_deadline_test.cpp
  unit/mailbox_test.cpp
  unit/sample_check_test.cpp
  unit/sample_file_test.cpp
  unit/baselines_test.cpp
  unit/agent_parts_test.cpp
  unit/agent_session_test.cpp
  unit/boundary_test.cpp
  unit/cli_test.cpp
  unit/delay_line_test.cpp
  unit/durable_state_test.cpp
  unit/controller_test.cpp
  unit/convergence_test.cpp
  unit/domain_lock_test.cpp
  unit/dvf_test.cpp
  unit/dynamics_test.cpp
  unit/join_book_test.cpp
  unit/launch_test.cpp
  unit/link_model_test.cpp
  unit/metrics_test.cpp
  unit/monitor_parts_test.cpp
  unit/monitor_session_test.cpp
  unit/network_choice_test.cpp
  unit/noise_test.cpp
  unit/parallel_test.cpp
  unit/perception_test.cpp
  unit/pgm_test.cpp
  unit/pheromone_tiles_test.cpp
  unit/rediscovery_test.cpp
  unit/process_groups_test.cpp
  unit/render_test.cpp
  unit/result_test.cpp
  unit/rng_test.cpp
  unit/run_journal_test.cpp
  unit/run_record_test.cpp
  unit/scenario_test.cpp
  unit/security_documents_test.cpp
  unit/simulation_test.cpp
  unit/spatial_index_test.cpp
  unit/thread_id_cache_test.cpp
  unit/world_parts_test.cpp
  unit/world_session_test.cpp
  unit/writing_cells_test.cpp
)
target_compile_definitions(swarm_unit_tests PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(swarm_unit_tests PRIVATE swarm::core swarm::dds_process swarm::config swarm::record swarm::render PkgConfig::CAIRO swarm::sim swarm::commands swarm::launch swarm::netlab swarm::bench swarm::dds swarm::world swarm::monitor swarm::agent swarm::schedule
                                               swarm::warnings GTest::gtest_main)
gtest_discover_tests(swarm_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The command line as a user meets it: exit codes and messages of the real binary.
# What the unit and cli labels run, for a build of only them (SWARM_TEST_TARGET in scripts/test).
add_custom_target(unit_and_cli_tests)
add_dependencies(unit_and_cli_tests swarm_unit_tests swarm swarm-world swarm-agent swarm-monitor swarm-netdelay)

add_test(NAME cli.exit_codes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/exit_codes.sh $<TARGET_FILE:swarm> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.exit_codes PROPERTIES LABELS cli)
# Every process of a short run, under this build's sanitizers if it has any.
add_test(NAME cli.impair_marked COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/impair_marked.sh $<TARGET_FILE:swarm>)
set_tests_properties(cli.impair_marked PROPERTIES LABELS cli RUN_SERIAL TRUE TIMEOUT 60 SKIP_RETURN_CODE 77)
add_test(NAME cli.distributed_run_clean COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/distributed_run.sh $<TARGET_FILE:swarm>)
set_tests_properties(cli.distributed_run_clean PROPERTIES LABELS cli RUN_SERIAL TRUE TIMEOUT 200)

# Real processes over real Fast DDS. One at a time: they check the whole host for leftovers.
add_executable(swarm_integration_tests integration/swarm_run_test.cpp integration/bad_samples_test.cpp
                                       integration/restart_test.cpp integration/security_test.cpp
                                       integration/node_test.cpp)
target_compile_definitions(swarm_integration_tests PRIVATE SWARM_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                                                           SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(swarm_integration_tests PRIVATE swarm::commands swarm::launch swarm::netlab swarm::sim swarm::config swarm::warnings GTest::gtest_main)
add_dependencies(swarm_integration_tests swarm swarm-world swarm-agent swarm-monitor)
gtest_discover_tests(swarm_integration_tests PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 240
                     DISCOVERY_TIMEOUT 60)

# A hundred agent processes on this host, and the simulator at 100,000 robots (label scale): alone, because
# they load both cores.
add_executable(swarm_scale_tests integration/scale_test.cpp)
target_compile_definitions(swarm_scale_tests PRIVATE SWARM_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                                                     SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(swarm_scale_tests PRIVATE swarm::record swarm::warnings GTest::gtest_main)
add_dependencies(swarm_scale_tests swarm swarm-world swarm-agent swarm-monitor)
gtest_discover_tests(swarm_scale_tests PROPERTIES LABELS scale RUN_SERIAL TRUE TIMEOUT 360 DISCOVERY_TIMEOUT 60)

# The container swarm of docker/compose.yml on this machine's Docker engine (builds the images); skipped
# with the reason where no engine answers. Alone: it loads both cores and checks the engine's leftovers.
add_test(NAME docker.compose_swarm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docker/compose_swarm_test.sh ${PROJECT_SOURCE_DIR}
                                          $<TARGET_FILE:swarm>)
set_tests_properties(docker.compose_swarm PROPERTIES LABELS docker SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 2700)
# The same image as a Docker Swarm mode stack (docker/stack.yml) on a single-node swarm it starts if none
# is active; after the Compose test, whose image build it reuses.
add_test(NAME docker.stack_swarm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docker/stack_swarm_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(docker.stack_swarm PROPERTIES LABELS docker SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 1800
                                                   DEPENDS docker.compose_swarm)
# A Docker Swarm cluster of three engine-in-container nodes on this machine (docker/cluster.sh): formed, the
# image run on every node, the stack run across them, removed; skipped where no engine answers or nodes
# cannot run.
add_test(NAME docker.cluster COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docker/cluster_test.sh ${PROJECT_SOURCE_DIR}
                                    $<TARGET_FILE:swarm>)
set_tests_properties(docker.cluster PROPERTIES LABELS "docker;cluster" SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                                               TIMEOUT 1800 DEPENDS docker.compose_swarm)

# Standard DDS: a participant of another implementation (Eclipse Cyclone DDS, types from its own idlc)
# reads a plain UDP run (label interop). Without cyclonedds-dev the test is skipped with the reason.
find_package(CycloneDDS CONFIG QUIET)
if(CycloneDDS_FOUND)
  idlc_generate(TARGET swarm_msgs_cyclone FILES ${PROJECT_SOURCE_DIR}/idl/swarm_msgs.idl
                DEFAULT_EXTENSIBILITY final)
  add_executable(cyclone_reader interop/cyclone_reader.c)
  target_link_libraries(cyclone_reader PRIVATE swarm_msgs_cyclone CycloneDDS::ddsc m)
  set(SWARM_CYCLONE_READER $<TARGET_FILE:cyclone_reader>)
else()
  set(SWARM_CYCLONE_READER "")
endif()
add_executable(swarm_interop_tests integration/interop_test.cpp)
target_compile_definitions(swarm_interop_tests PRIVATE SWARM_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                                                       SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                       SWARM_CYCLONE_READER="${SWARM_CYCLONE_READER}")
target_link_libraries(swarm_interop_tests PRIVATE swarm::record swarm::warnings GTest::gtest_main)
add_dependencies(swarm_interop_tests swarm swarm-world swarm-agent swarm-monitor)
if(CycloneDDS_FOUND)
  add_dependencies(swarm_interop_tests cyclone_reader)
endif()
gtest_discover_tests(swarm_interop_tests PROPERTIES LABELS interop RUN_SERIAL TRUE TIMEOUT 240 DISCOVERY_TIMEOUT 60)
