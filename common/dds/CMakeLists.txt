# focusdepth_dds: topics, QoS, participant and typed endpoints, the worker content filter. The only code besides
# services/ and tools/ that knows Fast DDS.
fd_library(dds SOURCES dds_settings.cpp endpoints.cpp health_reporter.cpp participant.cpp qos.cpp service_main.cpp worker_filter.cpp
           DEPS focusdepth_idl focusdepth_config fastrtps fastcdr Threads::Threads)
# The version every ServiceHealth carries, and service_main's --help/--version.
target_link_libraries(focusdepth_dds PUBLIC focusdepth_program)
