# focusdepth::msg::SweepInfo of idl/focusdepth.idl: the same fields in the same order (the wire is the same).
# acquisition -> depth_fit (and anyone): the plan of one sweep, sent before its first frame.
# plan_kind: a SweepPlanKind (an IDL enum is 4 octets on the wire)
uint32 PLAN_UNIFORM_DISTANCE=0
uint32 PLAN_UNIFORM_DIOPTERS=1
uint32 PLAN_DEPTH_OF_FIELD=2
uint32 PLAN_EXPLICIT=3

uint64 stamp_ns
uint32 sweep_id
uint32 plane_count
uint32 plan_kind
bool subsampled
float64[<=256] distance_m  # index i holds plane i+1
float64[<=256] power_dpt
uint32 width  # frame size of this sweep
uint32 height
