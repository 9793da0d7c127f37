fd_executable(lens_command SOURCES main.cpp DEPS focusdepth_dds)
