fd_library(config SOURCES deployment_file.cpp yaml_section.cpp DEPS yaml-cpp focusdepth_program)
