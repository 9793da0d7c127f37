fd_library(optics SOURCES optics_params.cpp two_lens_optics.cpp focal_sweep_plan.cpp DEPS focusdepth_config yaml-cpp)
