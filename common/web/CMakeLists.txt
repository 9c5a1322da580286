# The live dashboard's HTTP server (cpp-httplib); the page itself is plain files in web/.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_library(swarm_web src/dashboard.cpp)
add_library(swarm::web ALIAS swarm_web)
target_include_directories(swarm_web PUBLIC include)
target_compile_features(swarm_web PUBLIC cxx_std_20)
target_compile_definitions(swarm_web PRIVATE SWARM_SOURCE_WEB_DIR="${PROJECT_SOURCE_DIR}/web")
target_link_libraries(swarm_web PUBLIC swarm::core swarm::record PRIVATE PkgConfig::HTTPLIB Threads::Threads swarm::warnings)
