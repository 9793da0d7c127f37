# Integration tests: each tests/integration/*.sh is one ctest test, run with the build dir and source dir.
# Scripts that start processes put them in a loopback-only network namespace (see tests/integration/lib.sh).
file(GLOB scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.sh)
list(SORT scripts)
foreach(s ${scripts})
  get_filename_component(n ${s} NAME_WE)
  add_test(NAME integration.${n} COMMAND bash ${s} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(integration.${n} PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endforeach()
