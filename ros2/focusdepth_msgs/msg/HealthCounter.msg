# focusdepth::msg::HealthCounter of idl/focusdepth.idl: the same fields in the same order (the wire is the same).
# One named counter of a service's own (e.g. acquisition's camera stream: "camera_completed").

string<=32 name
uint64 value
