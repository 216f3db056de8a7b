version: 1
hal: file
file:
  sequence: /tmp/s01
  playback: free_run
  loop: true
  fault_seed: 7
  faults:
    - {kind: missing, camera: 2, first_frame: 100, last_frame: 160}
    - {kind: noise, camera: -1, first_frame: 10, last_frame: 12, probability: 0.5}
    - {kind: timestamp_offset, camera: 1, first_frame: 5, value: 90000000}
rig_format: opencv
rig: [cam0.yml, cam1.yml]
opencv_board_view: 0
tracker:
  filters: [cv]
  reinitialisation: coarse_pose
  prior_sigma: [0.03, 0.03, 0.03, 0.12, 0.12, 0.12, 0.12, 0.006, 0.006]
  moccd: {samples_per_camera: 32, gamma1: 0.5}
output:
  destination: 10.0.0.2:47800
  key_file: /etc/moccd/moccd.key
health: {stall_timeout_ms: 200, status_interval_ms: 500}
