# focusdepth_program: what a program knows about itself — the project's one version (version.hpp, generated into
# the build tree from project(VERSION)), its command line (command_line.hpp, program_main.hpp: the one layer every
# main uses, answering --help/--version/--log-level alike), its log (log.hpp), its stop on SIGINT/SIGTERM
# (stop_signal.hpp), where its data files are (data_dir.hpp: share/focusdepth of its install prefix, else deploy/
# of the source tree), and what it tells systemd (service_notifier.hpp: readiness, stop; watchdog_kicker.hpp: the
# watchdog kicks of a work loop), and the progress line of a long command on a terminal (progress.hpp).
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/program/version.hpp @ONLY)
fd_library(program SOURCES command_line.cpp data_dir.cpp log.cpp number_text.cpp program_main.cpp progress.cpp
                            service_notifier.cpp standard_options.cpp stop_signal.cpp watchdog_kicker.cpp)
target_include_directories(focusdepth_program PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
# The build tree's fallback only: an installed program finds its files beside itself.
target_compile_definitions(focusdepth_program PRIVATE FOCUSDEPTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
