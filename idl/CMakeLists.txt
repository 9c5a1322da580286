# DDS types, generated at build time by fastddsgen (never edited by hand).
find_program(FASTDDSGEN fastddsgen REQUIRED)

# swarm_add_idl_library(TARGET IDL_FILE): generates C++ for IDL_FILE into the build tree and makes a library.
function(swarm_add_idl_library target idl)
  get_filename_component(stem ${idl} NAME_WE)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/generated)
  set(sources ${out}/${stem}.cxx ${out}/${stem}PubSubTypes.cxx)
  set(headers ${out}/${stem}.h ${out}/${stem}PubSubTypes.h)
  add_custom_command(
    OUTPUT ${sources} ${headers}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
    # -replace: without it a second run keeps the old files and IDL edits are silently ignored.
    COMMAND ${FASTDDSGEN} -replace -cs -d ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
    COMMENT "fastddsgen ${idl}"
    VERBATIM)
  add_library(${target} ${sources})
  target_include_directories(${target} SYSTEM PUBLIC ${out})
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC fastrtps fastcdr)
endfunction()

swarm_add_idl_library(swarm_idl swarm_msgs.idl)
add_library(swarm::idl ALIAS swarm_idl)
