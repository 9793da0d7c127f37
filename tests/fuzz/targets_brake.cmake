# brake_monitor's network samples (DepthMap, VehicleState, SweepInfo): CDR → the fastddsgen type → the service's
# conversion (brake_monitor_inputs) → BrakeMonitorCore.
focusdepth_add_fuzzer(brake_monitor_samples SOURCES fuzz_brake_monitor_samples.cpp
  LIBS focusdepth_brake_monitor_inputs)
