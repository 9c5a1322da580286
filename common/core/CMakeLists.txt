# The algorithm core: Eigen and the standard library only (no DDS, no Protobuf, no logging).
add_library(swarm_core
  src/area_grid.cpp
  src/baselines.cpp
  src/boundary.cpp
  src/controller.cpp
  src/controllers.cpp
  src/convergence.cpp
  src/disperse.cpp
  src/dvf.cpp
  src/dynamics.cpp
  src/file.cpp
  src/link_model.cpp
  src/metrics.cpp
  src/noise.cpp
  src/parallel.cpp
  src/perception.cpp
  src/pheromone.cpp
  src/pgm.cpp
  src/rng.cpp
  src/spatial_index.cpp
)
add_library(swarm::core ALIAS swarm_core)
target_include_directories(swarm_core PUBLIC include)
target_compile_features(swarm_core PUBLIC cxx_std_20)
target_link_libraries(swarm_core PUBLIC Eigen3::Eigen PRIVATE swarm::warnings Threads::Threads)
