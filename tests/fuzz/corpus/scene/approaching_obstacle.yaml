# The brake demo: a textured obstacle (1.8 m × 1.4 m, a car's back) approaching from 12 m at 10 m/s over a road.
# The road (the ground 1.2 m below the lens) is cut into fronto-parallel bands, each at the geometric mean of the
# ground distances it spans, under a far textured backdrop at 40 m. The obstacle stops at 0.5 m (t = 1.15 s).
image: {width: 640, height: 480}
camera: {hfov_deg: 23.7}
noise: {full_well_e: 10000, read_noise_e: 6, exposure: 0.8}
seed: 3
layers:
  - name: backdrop
    distance_m: 40.0
    size_m: [30.0, 24.0]
    center_m: [0.0, 8.0]
    texture: {file: /usr/share/doc/opencv-doc/examples/data/building.jpg}
  - name: road_2_3m
    distance_m: 2.449
    size_m: [1.645, 0.490]
    center_m: [0.0, -1.2247]
    texture: {noise: {scale_px: 2, seed: 21}}
  - name: road_3_4.5m
    distance_m: 3.674
    size_m: [2.467, 0.490]
    center_m: [0.0, -1.2247]
    texture: {noise: {scale_px: 2, seed: 22}}
  - name: road_4.5_7m
    distance_m: 5.612
    size_m: [3.768, 0.535]
    center_m: [0.0, -1.2294]
    texture: {noise: {scale_px: 2, seed: 23}}
  - name: road_7_10m
    distance_m: 8.367
    size_m: [5.618, 0.430]
    center_m: [0.0, -1.2191]
    texture: {noise: {scale_px: 2, seed: 24}}
  - name: road_10_15m
    distance_m: 12.247
    size_m: [8.223, 0.490]
    center_m: [0.0, -1.2247]
    texture: {noise: {scale_px: 2, seed: 25}}
  - name: road_15_25m
    distance_m: 19.365
    size_m: [13.002, 0.620]
    center_m: [0.0, -1.2394]
    texture: {noise: {scale_px: 2, seed: 26}}
  - name: road_25_40m
    distance_m: 31.623
    size_m: [21.232, 0.569]
    center_m: [0.0, -1.2333]
    texture: {noise: {scale_px: 2, seed: 27}}
  - name: obstacle
    distance_m: 12.0
    size_m: [1.8, 1.4]
    center_m: [0.0, -0.5]
    texture: {file: /usr/share/doc/opencv-doc/examples/data/baboon.jpg}
    approach_speed_mps: 10.0
    min_distance_m: 0.5
