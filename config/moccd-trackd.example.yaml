# moccd-trackd configuration (installed as /etc/moccd/moccd-trackd.yaml).
# Read once at start and validated: an unknown key, a value out of range or a missing file stops the
# daemon with a message naming the key. Nothing is read again while it runs; restart to apply.
# Units: metres, radians, milliseconds where the key says _ms.
version: 1

# Capture backend: file (replay a recorded sequence), v4l2 (the cameras), libcamera (the cameras
# through libcamera; only in builds with libcamera-dev, others refuse it at start).
# `moccd-trackd --replay DIR` forces file and takes rig, person and initial pose from DIR.
hal: v4l2

v4l2:
  devices: [/dev/video0, /dev/video2, /dev/video4]   # camera i of the rig is devices[i]
  width: 640            # omit width and height to keep the devices' current size
  height: 480
  fps: 30               # frame interval requested from every camera
  # pairing_tolerance_ms: 2     # frames of one set lie within this of each other (default: half
                                # the frame interval; set it for cameras on a common trigger)
  # eof_offset_ms: 0            # devices that stamp the end of the frame: exposure plus readout,
                                # taken off those stamps for the start of exposure (latency)

libcamera:
  cameras: [any, any, any]   # libcamera camera ids in rig order ('cam --list' shows them);
                             # any: the next camera libcamera lists
  width: 640            # omit width and height for the pipeline's default size
  height: 480
  fps: 30               # through FrameDurationLimits, where the camera has that control
  # pairing_tolerance_ms: 2     # as for v4l2

file:
  sequence: /var/lib/moccd/sequences/s01   # a folder in the sequence format (dataset-format.md)
  playback: lockstep    # lockstep: every frame is tracked (waits for the tracker);
                        # recorded_rate: at the recorded rate, frames drop when the tracker is busy;
                        # free_run: as fast as files are read, frames drop when the tracker is busy
  loop: false           # start again at frame 0 at the end (soak tests)
  # fault_seed: 1
  # faults:             # injected camera trouble, for tests of the health paths
  #   - {kind: missing, camera: 2, first_frame: 100, last_frame: 160}
  # kinds: drop, missing, black, saturated, noise, stripes, freeze, timestamp_offset (value ns),
  #        delay (value us); camera -1 hits every camera; last_frame -1: to the end

# Calibration of the cameras, in camera order (docs/integration.md). rig_format:
#   rig_yaml  the project's rig.yaml (dataset-format.md)
#   kalibr    a Kalibr camchain.yaml; camera 0 defines the world frame
#   opencv    one OpenCV FileStorage file per camera: rig: [cam0.yml, cam1.yml, cam2.yml], with
#             opencv_board_view: N, the calibration view whose board defines the world frame
rig_format: rig_yaml
rig: /etc/moccd/rig.yaml

# The person at the station: forearm (elbow p1 to wrist p2) and hand (wrist to fingertip) lengths.
person:
  forearm_length: 0.27
  hand_length: 0.19

# Coarse pose where the person starts (and where re-initialisation looks, with coarse_pose):
# [p1x, p1y, p1z, alpha1, beta1, alpha2, beta2, r1, r4], world frame of the rig.
initial_pose: [0.10, -0.05, 1.20, 0.05, 1.70, 0.02, 1.65, 0.045, 0.042]

# `moccd-eval --config FILE` reads this section alone, and its `--set KEY=VALUE` takes the same
# dotted keys (e.g. tracker.moccd.max_iterations=10), so a setting can be evaluated before it runs.
tracker:
  filters: [ca, cv, cp]        # the bank: any of cp (constant position), cv (velocity), ca (acceleration)
  parallel_instances: true     # run the MOCCD instances on worker threads (one per extra filter)
  camera_mask: 7               # cameras used: bit c is camera c
  tracking_confirmation: 0.6   # confirmation for state tracking
  degraded_confirmation: 0.4   # below this a frame is bad: state lost, no valid pose
  max_weak_seconds: 0.5        # weak fits (below tracking_confirmation) stay valid this long after a strong one
  weak_valid_at_start: false   # true: the coarse initial pose counts as a strong fit, so weak fits
                               # right after start are valid too (false: only after a strong fit)
  min_hand_view_angle: 0.349   # radians; a fit whose hand is seen this nearly end-on by every
                               # camera is not valid: its fingertip is not seen (0: off)
  coast_frames: 2              # frames the filters coast on predictions before re-initialising
  reinitialisation: last_good  # last_good | coarse_pose
  nominal_fps: 25              # frame interval assumed when timestamps are missing or out of order
  # prior_sigma:   [0.0177778, 0.0177778, 0.0177778, 0.0533333, 0.0533333, 0.0533333, 0.0533333, 0.006, 0.006]
  # prior_fps: 15              # the rate prior_sigma holds at; faster frames narrow it by (15 / fps)^2
                               # (position and angles), slower ones keep it; 0: constant
  # initial_sigma: [0.05, 0.05, 0.05, 0.2, 0.2, 0.2, 0.2, 0.008, 0.008]
  moccd:                       # any field of moccd_params.hpp by its name; defaults otherwise
    hand_outline: paper        # paper (flat hand, fingers together) | pointing (a task that points)
    samples_per_camera: 48
    max_iterations: 20

output:
  destination: 127.0.0.1:47800       # the controller's unicast IPv4 address and UDP port
  key_file: /etc/moccd/moccd.key     # 64 hex digits; refused when others may read it
  session_file: /var/lib/moccd/session   # keeps session numbers increasing across restarts

health:
  stall_timeout_ms: 500        # no tracking result this long: a datagram with state lost goes out;
                               # a thread stuck this long also withholds systemd's watchdog
  status_interval_ms: 1000     # status line to stderr (the journal) and systemd's STATUS
  camera_back_sets: 30         # a camera missing from a set raises a camera_lost alert at once; after
                               # that only once it was in this many sets in a row again, so a camera
                               # that comes and goes alerts once, not every set
  # Before the tracker, a camera is left out of a frame set (the state degrades; counted on the
  # status line) when it repeats its previous image exactly (frozen), when it was exposed apart
  # from the others, or when its image has no spatial structure (i.i.d. noise, constant):
  min_image_structure: 0.5     # least neighbour-pixel correlation of the image's best 32x32 tile
                               # (0..0.95; 0: off). i.i.d. noise gives about 0, the rendered
                               # benchmark's images at least 0.978 (docs/reliability.md)
  # max_skew_ms: 50            # cameras of a set stamped further apart than this are not fused:
                               # the largest group within it is kept. Not given (the default): the
                               # capture's pairing tolerance, half the frame interval (16.7 ms at
                               # 30 fps, 100 ms at 5 fps). A value tighter than that is refused: a
                               # camera that reconnects out of phase would be paired but left out
                               # of every set for good
