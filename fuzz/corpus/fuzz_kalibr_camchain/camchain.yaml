cam0:
  cam_overlaps: [1, 2]
  camera_model: pinhole
  distortion_coeffs: [-0.28, 0.07, 0.0002, -0.0001]
  distortion_model: radtan
  intrinsics: [461.6, 460.3, 366.2, 249.0]
  resolution: [752, 480]
  rostopic: /cam0/image_raw
cam1:
  T_cn_cnm1:
  - [0.0, -1.0, 0.0, 0.11]
  - [1.0, 0.0, 0.0, 0.002]
  - [0.0, 0.0, 1.0, 0.0005]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [0, 2]
  camera_model: pinhole
  distortion_coeffs: [-0.27, 0.066, -0.0003, 0.00002]
  distortion_model: radtan
  intrinsics: [460.1, 458.7, 379.3, 256.2]
  resolution: [752, 480]
  rostopic: /cam1/image_raw
cam2:
  T_cn_cnm1:
  - [1.0, 0.0, 0.0, -0.05]
  - [0.0, 0.0, -1.0, 0.0]
  - [0.0, 1.0, 0.0, 0.3]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: pinhole
  distortion_coeffs: [0.0, 0.0, 0.0, 0.0]
  distortion_model: none
  intrinsics: [600.0, 600.0, 376.0, 240.0]
  resolution: [752, 480]
  rostopic: /cam2/image_raw
