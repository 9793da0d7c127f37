# focusdepth_idl: the C++ types and TopicDataTypes fastddsgen makes from focusdepth.idl, generated at build time
# into the build tree (nothing generated is committed).
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(idl_file ${CMAKE_CURRENT_SOURCE_DIR}/focusdepth.idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gen_sources ${gen_dir}/focusdepth.cxx ${gen_dir}/focusdepthPubSubTypes.cxx)
set(gen_headers ${gen_dir}/focusdepth.h ${gen_dir}/focusdepthPubSubTypes.h)

add_custom_command(
  OUTPUT ${gen_sources} ${gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} ${idl_file} > ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen.log
  DEPENDS ${idl_file}
  COMMENT "fastddsgen focusdepth.idl"
  VERBATIM)

add_library(focusdepth_idl STATIC ${gen_sources} ${gen_headers})
# Generated code: no project warnings (it does not pass -Wpedantic cleanly), and its headers are SYSTEM so that
# including them does not warn in our own targets either.
target_include_directories(focusdepth_idl SYSTEM PUBLIC $<BUILD_INTERFACE:${gen_dir}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/focusdepth/idl>)
target_compile_options(focusdepth_idl PRIVATE -w)
target_link_libraries(focusdepth_idl PUBLIC fastrtps fastcdr)
set_target_properties(focusdepth_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_subdirectory(ros2_compat)
