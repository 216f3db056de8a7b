version: 1
cameras:
  - name: cam0
    resolution: [640, 480]
    intrinsics: [500.0, 510.0, 319.5, 239.5]
    distortion: [-0.25, 0.08, 0.001, -0.0005, -0.01]
    T_cam_world: [1, 0, 0, 0,
                  0, 1, 0, 0,
                  0, 0, 1, 0,
                  0, 0, 0, 1]
  - name: cam1
    resolution: [1280, 1024]
    intrinsics: [900.0, 900.0, 640.0, 512.0]
    distortion: [0.0, 0.0, 0.0, 0.0, 0.0]
    T_cam_world: [0, -1, 0, 0.1,
                  1, 0, 0, -0.2,
                  0, 0, 1, 1.5,
                  0, 0, 0, 1]
