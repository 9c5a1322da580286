add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(record)
add_subdirectory(sim)
