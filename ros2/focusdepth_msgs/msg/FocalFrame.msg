# focusdepth::msg::FocalFrame of idl/focusdepth.idl: the same fields in the same order (the wire is the same).
# acquisition -> one focus_measure worker: one frame of a sweep.
# worker_id MUST stay the first member: the worker content filter reads it at a fixed CDR offset.
# `encoding` holds a PixelEncoding value as an octet: fastddsgen 2.3 marks any struct with an enum member as
# unbounded, and an unbounded type cannot use data sharing, which this (the one heavy) topic needs.
# encoding: a PixelEncoding value as an octet
uint8 MONO8=0
uint8 MONO16=1
uint8 MONO32F=2

uint32 worker_id
uint64 stamp_ns
uint32 sweep_id
uint32 plane_index
uint64 frame_id  # camera's frame counter
float64 focus_distance_m
float64 power_dpt
float64 exposure_us
uint32 width
uint32 height
uint8 encoding  # a PixelEncoding value
uint8[<=1310720] pixels  # row-major, no padding; 1280x1024 MONO8 or 1280x512 MONO16
