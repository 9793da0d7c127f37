# focusdepth_dds: topics, QoS, participant and typed endpoints, the worker content filter, the DDS Security files'
# checks (OpenSSL, which Fast DDS's security plugins use too). The only code besides services/ and tools/ that
# knows Fast DDS.
find_package(OpenSSL REQUIRED)
fd_library(dds SOURCES dds_security.cpp dds_settings.cpp discovery_trace.cpp endpoints.cpp health_reporter.cpp local_frame_receiver.cpp
                       local_frame_sender.cpp participant.cpp qos.cpp service_main.cpp topic_names.cpp worker_filter.cpp
           DEPS focusdepth_idl focusdepth_config fastrtps fastcdr OpenSSL::Crypto Threads::Threads)
# The version every ServiceHealth carries, and service_main's --help/--version.
target_link_libraries(focusdepth_dds PUBLIC focusdepth_program)
