# The network lab: network namespaces on a bridge, kernel-level loss (iptables) and delay (NFQUEUE, this
# kernel has no tc netem) between agent hosts, and swarm-netdelay, the delayer (docs/network.md).
add_library(swarm_netlab src/delay_line.cpp src/kernel_impairment.cpp src/netns_lab.cpp)
add_library(swarm::netlab ALIAS swarm_netlab)
target_include_directories(swarm_netlab PUBLIC include)
target_compile_features(swarm_netlab PUBLIC cxx_std_20)
target_link_libraries(swarm_netlab PUBLIC swarm::core swarm::record PRIVATE swarm::app swarm::warnings)

find_package(PkgConfig REQUIRED)
pkg_check_modules(NETFILTER_QUEUE REQUIRED IMPORTED_TARGET libnetfilter_queue)
add_executable(swarm-netdelay netdelay_main.cpp)
target_link_libraries(swarm-netdelay PRIVATE swarm::netlab swarm::app PkgConfig::NETFILTER_QUEUE spdlog::spdlog swarm::warnings)
set_target_properties(swarm-netdelay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
