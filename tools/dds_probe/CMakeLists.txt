# dds_probe: a participant of any name that counts what it receives and forges what it is told to (DepthMap,
# VehicleState): what an intruder or another team's consumer would be, for the DDS Security tests.
fd_executable(dds_probe SOURCES main.cpp DEPS focusdepth_dds)
