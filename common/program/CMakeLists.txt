# focusdepth_program: what a program knows about itself — the project's one version (version.hpp, generated into
# the build tree from project(VERSION)) and the --help/--version answer every executable gives.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/program/version.hpp @ONLY)
fd_library(program SOURCES standard_options.cpp)
target_include_directories(focusdepth_program PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
