version: 1
name: s03_screw_fist
frames: 120
fps: 15
forearm_length: 0.27
hand_length: 0.19
init: [0.100000, -0.050000, 1.200000, 0.050000, 1.700000, 0.020000, 1.650000, 0.045000, 0.042000]   # coarse phi at frame 0, not the ground truth
configuration: fist
motion: screw
