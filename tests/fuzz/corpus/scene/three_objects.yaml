# Thesis section 3.1.2: three textured objects at 1 m, 2 m and 4 m in front of a far textured wall (the lab).
# The pinhole is 23.7° wide (a 4.2 m field at 10 m, as the thesis's later camera); 640×480 like the acA640-750um.
# Each object is ~190 px wide in the image, so all three are equally resolved.
image: {width: 640, height: 480}
camera: {hfov_deg: 23.7}
noise: {full_well_e: 10000, read_noise_e: 6, exposure: 0.8}
seed: 1
layers:
  - name: wall
    distance_m: 12.0
    size_m: [6.0, 4.8]
    texture: {file: /usr/share/doc/opencv-doc/examples/data/graf1.png}
  - name: object_4m
    distance_m: 4.0
    size_m: [0.50, 0.40]
    center_m: [0.55, 0.10]
    texture: {file: /usr/share/doc/opencv-doc/examples/data/fruits.jpg}
  - name: object_2m
    distance_m: 2.0
    size_m: [0.25, 0.20]
    center_m: [0.0, -0.02]
    texture: {file: /usr/share/doc/opencv-doc/examples/data/baboon.jpg}
  - name: object_1m
    distance_m: 1.0
    size_m: [0.12, 0.10]
    center_m: [-0.12, 0.02]
    texture: {file: /usr/share/doc/opencv-doc/examples/data/board.jpg}
