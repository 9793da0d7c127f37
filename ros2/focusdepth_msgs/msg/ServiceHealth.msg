# focusdepth::msg::ServiceHealth of idl/focusdepth.idl: the same fields in the same order (the wire is the same).
# every service -> anyone: heartbeat with counters.
# state: a HealthState (an IDL enum is 4 octets on the wire)
uint32 HEALTH_STARTING=0
uint32 HEALTH_OK=1
uint32 HEALTH_DEGRADED=2
uint32 HEALTH_FAILED=3
uint32 HEALTH_STOPPING=4

string<=32 service  # key of the IDL type (a .msg has none).
uint32 instance  # key of the IDL type (a .msg has none).
uint64 stamp_ns
uint32 state
uint64 received
uint64 published
uint64 errors
string<=240 last_error
float64 temperature_c  # a device's temperature where the service owns one, else NaN
HealthCounter[<=32] counters  # the service's own counters, by name (HealthReporter::set_counter)
string<=16 version  # the project version of the service (CMake project(VERSION))
