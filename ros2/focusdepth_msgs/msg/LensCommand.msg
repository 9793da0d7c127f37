# focusdepth::msg::LensCommand of idl/focusdepth.idl: the same fields in the same order (the wire is the same).
# acquisition -> lens_control: set the lens for one plane of one sweep, or start the triangle.
# drive: a LensDrive (an IDL enum is 4 octets on the wire)
uint32 LENS_DRIVE_POWER=0
uint32 LENS_DRIVE_TRIANGLE=1

uint64 stamp_ns
uint32 sweep_id
uint32 plane_index  # 1-based; 0 = not part of a sweep (a manual command)
float64 target_power_dpt  # LENS_DRIVE_POWER
uint32 drive
float64 low_dpt  # LENS_DRIVE_TRIANGLE: the swing and a full cycle's period
float64 high_dpt
float64 period_s
