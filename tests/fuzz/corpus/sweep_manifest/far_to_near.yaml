frames:
  - file: frame_003.png
    index: 3
    focus_distance_m: 2.0
  - {file: frame_001.png, index: 1, focus_distance_m: 4.0}
  - {file: frame_002.png, index: 2, focus_distance_m: 3.0}
optics: {focal_length_mm: 25.2}
