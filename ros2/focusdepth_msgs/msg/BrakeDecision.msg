# focusdepth::msg::BrakeDecision of idl/focusdepth.idl: the same fields in the same order (the wire is the same).
# state: a BrakeState (an IDL enum is 4 octets on the wire)
uint32 CLEAR=0
uint32 WARN=1
uint32 BRAKE=2
uint32 FAULT=3

uint64 stamp_ns
uint32 sweep_id  # the depth map it was made from
uint32 state
string<=160 reason
float64 distance_m  # nearest reliable obstacle in the region of interest (NaN if none)
float64 ttc_s  # time to collision (+inf if not closing)
