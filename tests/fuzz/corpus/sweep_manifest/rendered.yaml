# focusdepth sweep manifest: frames in sweep order, files relative to this folder
frames:
  - {file: frame_001.png, index: 1, focus_distance_m: 0.75, stamp_ns: 1797142200005100000}
  - {file: frame_002.png, index: 2, focus_distance_m: 1, stamp_ns: 1797142200010200000}
  - {file: frame_003.png, index: 3, focus_distance_m: 1.25, stamp_ns: 1797142200015300000}
  - {file: frame_004.png, index: 4, focus_distance_m: 1.5, stamp_ns: 1797142200020400000}
  - {file: frame_005.png, index: 5, focus_distance_m: 1.75, stamp_ns: 1797142200025500000}
optics:
  focal_length_mm: 25.2
  sensor_distance_mm: 49
  lens_separation_mm: 110
  aperture_radius_mm: 3.2
  pixel_pitch_um: 4.8
  blur_floor_px: 0.8
