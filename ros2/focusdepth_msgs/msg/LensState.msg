# focusdepth::msg::LensState of idl/focusdepth.idl: the same fields in the same order (the wire is the same).
# lens_control -> acquisition: what the lens did with a LensCommand (and, with plane_index 0, periodic state).
# status: a LensStatus (an IDL enum is 4 octets on the wire)
uint32 LENS_OK=0
uint32 LENS_TIMEOUT=1
uint32 LENS_BAD_REPLY=2
uint32 LENS_OUT_OF_RANGE=3
uint32 LENS_TEMPERATURE=4
uint32 LENS_NOT_CONNECTED=5
uint32 LENS_DEVICE_ERROR=6
# drive: a LensDrive (an IDL enum is 4 octets on the wire)
uint32 LENS_DRIVE_POWER=0
uint32 LENS_DRIVE_TRIANGLE=1

uint64 stamp_ns
uint32 sweep_id  # echoes the command
uint32 plane_index  # echoes the command
float64 target_power_dpt
float64 applied_power_dpt  # read back from the device (NaN if unknown)
bool settled  # true once the settle time has passed after a successful write
float64 settle_time_s
uint32 status
string<=160 message  # empty when status is LENS_OK
float64 temperature_c  # NaN if unknown
uint32 drive  # what the lens runs now (echoes a LensCommand's drive)
# LENS_DRIVE_TRIANGLE: the waveform, so that any process computes the drive's power at a time t (ns, system
# clock) as a TriangleSweep(low_dpt, high_dpt, period_s, origin): at wave_origin_ns it was low_dpt, rising.
uint64 wave_origin_ns
float64 low_dpt
float64 high_dpt
float64 period_s  # as applied (the device takes whole mHz)
