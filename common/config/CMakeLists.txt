fd_library(config SOURCES deployment_file.cpp number_text.cpp yaml_section.cpp DEPS yaml-cpp focusdepth_program)
