# libFuzzer targets (the `fuzz` preset: clang, ASan + UBSan, libraries built with -fsanitize=fuzzer-no-link).
#
# Convention: every tests/fuzz/targets_*.cmake is included and adds its targets with
#   focusdepth_add_fuzzer(NAME SOURCES a.cpp ... LIBS focusdepth_x ...)
# which builds the executable fuzz_NAME (part of the `fuzzers` target the preset builds) whose seed corpus is
# tests/fuzz/corpus/NAME/. `make fuzz` (tests/fuzz/run.sh) runs each of them on a copy of its corpus.
add_custom_target(fuzzers)
set(FOCUSDEPTH_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})

function(focusdepth_add_fuzzer name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT EXISTS ${FOCUSDEPTH_FUZZ_DIR}/corpus/${name})
    message(FATAL_ERROR "fuzz target ${name}: no seed corpus tests/fuzz/corpus/${name}/")
  endif()
  add_executable(fuzz_${name} ${A_SOURCES})
  target_compile_options(fuzz_${name} PRIVATE ${FOCUSDEPTH_WARNINGS})
  target_include_directories(fuzz_${name} PRIVATE ${FOCUSDEPTH_FUZZ_DIR})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE ${A_LIBS})
  add_dependencies(fuzzers fuzz_${name})
  set_property(GLOBAL APPEND PROPERTY FOCUSDEPTH_FUZZERS ${name})
endfunction()

file(GLOB target_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/targets_*.cmake)
list(SORT target_lists)
foreach(list_file ${target_lists})
  include(${list_file})
endforeach()

# The runner reads which targets exist from here (one name a line).
get_property(fuzzer_names GLOBAL PROPERTY FOCUSDEPTH_FUZZERS)
list(SORT fuzzer_names)
list(JOIN fuzzer_names "\n" fuzzer_lines)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzzers.txt "${fuzzer_lines}\n")

# Writes the generated seeds (serialized samples, a saved SWEEP.yaml); not run by the build (see make_seeds.cpp).
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE focusdepth_io focusdepth_camera_msg)
add_dependencies(fuzzers fuzz_make_seeds)
