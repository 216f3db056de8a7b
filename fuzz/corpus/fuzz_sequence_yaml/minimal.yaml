version: 1
name: x
frames: 5
fps: 25
forearm_length: 0.27
hand_length: 0.19
init: [0.1, -0.05, 1.2, 0.05, 1.7, 0.02, 1.65, 0.045, 0.042]
