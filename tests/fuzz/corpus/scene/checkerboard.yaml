# A 30 cm × 30 cm checkerboard (8×8 squares) in front of a far textured wall, for depth-accuracy sweeps: the
# evaluation tool moves layer `board` (index 1) to each test distance with Scene::set_layer_distance.
image: {width: 640, height: 480}
camera: {hfov_deg: 23.7}
noise: {full_well_e: 10000, read_noise_e: 6, exposure: 0.8}
seed: 2
layers:
  - name: wall
    distance_m: 15.0
    size_m: [8.0, 6.0]
    texture: {noise: {scale_px: 3, seed: 11}}
  - name: board
    distance_m: 2.0
    size_m: [0.30, 0.30]
    texture: {checkerboard: {squares: 8}}
