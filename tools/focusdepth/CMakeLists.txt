# focusdepth_cli: the tool's pieces other than its commands (option parsing; eval/: the thesis/HCI14 evaluation,
# metrics and tables), a library so that tests/unit/cli can test them. The streaming depth run is common/offline.
# The executable: main.cpp + every cmd_*.cpp and eval/cmd_eval.cpp; devices/ (lens, camera) with the device stack;
# dds_clients/ (record, replay, depth-maps, depth-image) with the DDS layer.
fd_library(cli
  SOURCES command.cpp depth_cli_options.cpp sweep_plan_options.cpp plot_canvas.cpp probe_plot.cpp
          eval/eval_metrics.cpp eval/thesis_results.cpp eval/eval_experiments.cpp eval/eval_report.cpp
          eval/eval_csv.cpp eval/eval_plot.cpp eval/eval_hci14_loo.cpp eval/eval_structure.cpp
  DEPS focusdepth_offline focusdepth_io focusdepth_focus focusdepth_depth focusdepth_optics focusdepth_sim
       focusdepth_program ${OpenCV_LIBS})
target_include_directories(focusdepth_cli PUBLIC ${PROJECT_SOURCE_DIR}/tools)  # "focusdepth/…"
target_sources(focusdepth_cli PRIVATE eval/eval_reliability.cpp)  # the confidence's reliability table
# --calibration (depth_cli_options): the calibrate output's reader.
target_link_libraries(focusdepth_cli PUBLIC focusdepth_calibration)

file(GLOB cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/eval/cmd_*.cpp)
# The device tools (lens, camera) need the device stack (libusb, Aravis): added below only when it is built.
file(GLOB device_cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/devices/cmd_*.cpp)
fd_executable(focusdepth SOURCES main.cpp ${cmd_sources} DEPS focusdepth_cli focusdepth_calibration Threads::Threads)
# `eval` finds ../shared/data/hci14 beside the source tree when run from anywhere (data files: program/data_dir).
target_compile_definitions(focusdepth PRIVATE FOCUSDEPTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET focusdepth_dds)
  file(GLOB dds_cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dds_clients/dds_cmd_*.cpp)
  if(dds_cmd_sources)
    # dds_command_settings: the deployment → DdsSettings rule the DDS commands (record, replay) share.
    target_sources(focusdepth PRIVATE ${dds_cmd_sources} ${CMAKE_CURRENT_SOURCE_DIR}/dds_clients/dds_command_settings.cpp)
    target_link_libraries(focusdepth PRIVATE focusdepth_dds focusdepth_camera_msg)  # record, replay: FocalFrame pixels
    target_link_libraries(focusdepth PRIVATE focusdepth_workers)  # replay: which worker gets the next frame
    target_link_libraries(focusdepth PRIVATE focusdepth_ros2_compat_idl)  # depth-image: sensor_msgs
    # record --mcap: the IDL's text is each channel's schema, built into the tool (rewritten only when it changes).
    file(READ ${PROJECT_SOURCE_DIR}/idl/focusdepth.idl fd_idl_text)
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/focusdepth_idl_text.hpp.new
         "#pragma once\n// Generated from idl/focusdepth.idl by tools/focusdepth/CMakeLists.txt.\n"
         "inline constexpr const char kFocusdepthIdlText[] = R\"fdidl(${fd_idl_text})fdidl\";\n")
    configure_file(${CMAKE_CURRENT_BINARY_DIR}/generated/focusdepth_idl_text.hpp.new
                   ${CMAKE_CURRENT_BINARY_DIR}/generated/focusdepth_idl_text.hpp COPYONLY)
    target_include_directories(focusdepth PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  endif()
endif()
if(TARGET PkgConfig::ARAVIS AND TARGET PkgConfig::LIBUSB)
  foreach(src ${device_cmd_sources})
    if(EXISTS ${src})
      target_sources(focusdepth PRIVATE ${src})
    endif()
  endforeach()
  target_link_libraries(focusdepth PRIVATE focusdepth_lens focusdepth_camera)
endif()
