# Pictures of runs: the swarm on its map and plots, drawn with cairo, written as PNG (compressed by libdeflate).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)
pkg_check_modules(DEFLATE REQUIRED IMPORTED_TARGET GLOBAL libdeflate)
add_library(swarm_render src/render.cpp)
add_library(swarm::render ALIAS swarm_render)
target_include_directories(swarm_render PUBLIC include)
target_compile_features(swarm_render PUBLIC cxx_std_20)
target_link_libraries(swarm_render PUBLIC swarm::core swarm::record PRIVATE PkgConfig::CAIRO PkgConfig::DEFLATE swarm::warnings)
