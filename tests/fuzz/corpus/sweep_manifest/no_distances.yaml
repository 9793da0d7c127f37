frames:
  - {file: frame_001.png, index: 1}
  - {file: frame_002.png, index: 2}
  - {file: frame_003.png, index: 3}
