# Small helpers so that each module's CMakeLists.txt stays a few lines long.

# fd_add_subdirectories(ROOT): add ROOT/CMakeLists.txt if present, else every ROOT/*/CMakeLists.txt.
function(fd_add_subdirectories root)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${root}/CMakeLists.txt)
    add_subdirectory(${root})
    return()
  endif()
  file(GLOB children LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/${root}/*)
  list(SORT children)
  foreach(child ${children})
    if(IS_DIRECTORY ${child} AND EXISTS ${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()

# fd_library(NAME SOURCES ... DEPS ...): static library focusdepth_NAME, include root common/ (include/focusdepth
# once installed: the interface package, cmake/FocusdepthPackage.cmake, exports some of these libraries).
function(fd_library name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_library(focusdepth_${name} STATIC ${A_SOURCES})
  target_include_directories(focusdepth_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/common>
                                                       $<INSTALL_INTERFACE:include/focusdepth>)
  target_compile_options(focusdepth_${name} PRIVATE ${FOCUSDEPTH_WARNINGS})
  target_link_libraries(focusdepth_${name} PUBLIC ${A_DEPS})
  set_target_properties(focusdepth_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# fd_executable(NAME SOURCES ... DEPS ...): an executable with the project's warnings, its version and --help
# (focusdepth_program), installed to bin/.
function(fd_executable name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_compile_options(${name} PRIVATE ${FOCUSDEPTH_WARNINGS})
  target_link_libraries(${name} PRIVATE ${A_DEPS} focusdepth_program)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# fd_module_binaries(PREFIX LIBS...): for every sub-folder <m> of the current source dir, either add its own
# CMakeLists.txt, or build its *.cpp into PREFIX_<m> linked to focusdepth_<m> and LIBS. Returns the targets made
# in FD_MODULE_TARGETS (parent scope) so the caller can register them (tests) or not (benchmarks).
function(fd_module_binaries prefix)
  set(made "")
  file(GLOB modules LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT modules)
  foreach(dir ${modules})
    if(NOT IS_DIRECTORY ${dir})
      continue()
    endif()
    get_filename_component(m ${dir} NAME)
    if(EXISTS ${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
      continue()
    endif()
    file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(NOT srcs OR NOT TARGET focusdepth_${m})
      continue()
    endif()
    add_executable(${prefix}_${m} ${srcs})
    target_compile_options(${prefix}_${m} PRIVATE ${FOCUSDEPTH_WARNINGS})
    target_compile_definitions(${prefix}_${m} PRIVATE
      FOCUSDEPTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      FOCUSDEPTH_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
    target_link_libraries(${prefix}_${m} PRIVATE focusdepth_${m} ${ARGN})
    list(APPEND made ${prefix}_${m})
  endforeach()
  set(FD_MODULE_TARGETS ${made} PARENT_SCOPE)
endfunction()
