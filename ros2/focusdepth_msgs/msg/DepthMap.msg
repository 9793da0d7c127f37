# focusdepth::msg::DepthMap of idl/focusdepth.idl: the same fields in the same order (the wire is the same).
# depth_fit -> brake_monitor (and anyone): the depth of one sweep.

uint64 stamp_ns
uint32 sweep_id
uint32 width
uint32 height
bool metric  # true: depth in metres; false: in plane-index units
float32[<=307200] depth  # NaN = unknown
float32[<=307200] confidence  # [0, 1]
float64 coverage  # fraction of pixels with a depth
uint32 frames_used
uint32 frames_expected
bool complete  # false: timed out or lost frames; see missing_planes
uint32[<=256] missing_planes
float64 latency_s  # first frame's stamp -> this map
string<=16 method  # the estimator that made it: heisenberg | model | gauss (depth_method.hpp)
