# focusdepth::msg::VehicleState of idl/focusdepth.idl: the same fields in the same order (the wire is the same).

uint64 stamp_ns
float64 speed_mps
float64 accel_mps2
