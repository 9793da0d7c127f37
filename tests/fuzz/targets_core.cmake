# The core's inputs: files (SWEEP.yaml, deployment, scene, images), lens replies, frames, and the services' network
# samples (CDR → the fastddsgen type → the service's checks → its core).
focusdepth_add_fuzzer(sweep_manifest SOURCES fuzz_sweep_manifest.cpp LIBS focusdepth_io focusdepth_idl)
focusdepth_add_fuzzer(deployment SOURCES fuzz_deployment.cpp
  LIBS focusdepth_config focusdepth_depth_fit focusdepth_focus_measure focusdepth_acquisition focusdepth_camera
       focusdepth_optics focusdepth_idl)
focusdepth_add_fuzzer(scene SOURCES fuzz_scene.cpp LIBS focusdepth_sim focusdepth_idl)
focusdepth_add_fuzzer(lens_reply SOURCES fuzz_lens_reply.cpp LIBS focusdepth_lens focusdepth_idl)
focusdepth_add_fuzzer(focal_frame SOURCES fuzz_focal_frame.cpp LIBS focusdepth_camera_msg)
focusdepth_add_fuzzer(frame_image SOURCES fuzz_frame_image.cpp LIBS focusdepth_io focusdepth_idl)
focusdepth_add_fuzzer(focus_measure_frame SOURCES fuzz_focus_measure_frame.cpp
  LIBS focusdepth_focus_measure focusdepth_camera_msg)
focusdepth_add_fuzzer(depth_fit_samples SOURCES fuzz_depth_fit_samples.cpp LIBS focusdepth_depth_fit_inputs)
focusdepth_add_fuzzer(acquisition_lens_state SOURCES fuzz_acquisition_lens_state.cpp
  LIBS focusdepth_acquisition_inputs)
