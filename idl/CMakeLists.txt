# focusdepth_idl: the C++ types and TopicDataTypes fastddsgen makes from focusdepth.idl (the interface) and
# focusdepth_local.idl (same-host zero-copy twins), generated at build time into the build tree (nothing generated
# is committed).
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gen_sources)
set(gen_headers)
foreach(stem focusdepth focusdepth_local)
  set(sources ${gen_dir}/${stem}.cxx ${gen_dir}/${stem}PubSubTypes.cxx)
  set(headers ${gen_dir}/${stem}.h ${gen_dir}/${stem}PubSubTypes.h)
  add_custom_command(
    OUTPUT ${sources} ${headers}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
    COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} ${CMAKE_CURRENT_SOURCE_DIR}/${stem}.idl >
            ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen_${stem}.log
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stem}.idl
    COMMENT "fastddsgen ${stem}.idl"
    VERBATIM)
  list(APPEND gen_sources ${sources})
  list(APPEND gen_headers ${headers})
endforeach()

add_library(focusdepth_idl STATIC ${gen_sources} ${gen_headers})
# Generated code: no project warnings (it does not pass -Wpedantic cleanly), and its headers are SYSTEM so that
# including them does not warn in our own targets either.
target_include_directories(focusdepth_idl SYSTEM PUBLIC $<BUILD_INTERFACE:${gen_dir}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/focusdepth/idl>)
target_compile_options(focusdepth_idl PRIVATE -w)
target_link_libraries(focusdepth_idl PUBLIC fastrtps fastcdr)
set_target_properties(focusdepth_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_subdirectory(ros2_compat)
