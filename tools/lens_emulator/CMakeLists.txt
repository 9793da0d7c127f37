fd_executable(lens_emulator SOURCES main.cpp DEPS focusdepth_lens focusdepth_config util)
