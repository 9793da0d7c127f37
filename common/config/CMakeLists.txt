fd_library(config SOURCES yaml_section.cpp DEPS yaml-cpp)
