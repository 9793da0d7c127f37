# focusdepth::msg::FocusMeasure of idl/focusdepth.idl: the same fields in the same order (the wire is the same).
# focus_measure -> depth_fit: the focus measure of one frame, on a grid of `stride` full-resolution pixels.

uint64 stamp_ns
uint32 sweep_id
uint32 plane_index
uint32 worker_id
uint64 frame_stamp_ns  # the FocalFrame's stamp, for end-to-end latency
float64 focus_distance_m
uint32 width  # of the measure grid
uint32 height
uint32 stride
float32[<=307200] values  # row-major, >= 0; 640x480 at stride 1
