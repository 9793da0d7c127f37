# Single-host deployment: every service on this machine, lens and camera simulated (lens_emulator, fake_camera).
# One section per service or concern; each is read by its owner, which rejects unknown keys. The list of
# sections a deployment may have is common/config/deployment_file.cpp.

dds:
  profile_file: ../dds/local.xml     # relative to this file; FOCUSDEPTH_DDS_PROFILE overrides
  domain_id: 0                       # FOCUSDEPTH_DDS_DOMAIN overrides
  zero_copy: false                   # true: same-host FocalFrame by data sharing with loans (README; not with
                                     # security on); FOCUSDEPTH_DDS_ZERO_COPY=on|off overrides
  security:                          # DDS Security 1.1 (README "DDS Security"): authenticated, access-controlled,
    enabled: true                    # encrypted; FOCUSDEPTH_DDS_SECURITY=off disables it for a process (dev/tests)
    dir: ../../out/security          # relative to this file: deploy/security/focusdepth-pki init + services DIR
    # identity: NAME                 # default: the process's role (depth_fit, focus_measure_<worker id>, record…)

lens_control:
  device: /dev/ttyACM0               # the Lens Driver's CDC-ACM port; the demo passes the emulator's pty instead
  firmware: auto                     # auto (ask the device) | A | B | C | E | F
  temperature_limits_c: [20.0, 60.0] # lower, upper: required before focal-power mode
  settle_time_s: 0.005               # thesis: 5 ms per plane
  reply_timeout_s: 0.1
  attempts: 3                        # tries per exchange, on bad CRC / bad echo / short read / timeout
  reconnect_period_s: 2.0            # while the device is missing or silent
  health_period_s: 1.0               # ServiceHealth heartbeat (and temperature) period
  instance: 0

focus:                               # the operator every focus worker runs (measure, levels, window, stride, ...)
  first_level: auto                  # 1-4 | auto: from the sweep: plan below (acquisition's), level 3 with a
                                     # window >= 32 when its planes are >= 3 px of blur apart (10 frames), else 1

focus_measure:                       # each worker (focus_measure --worker-id K); the operator itself is `focus:`
  queue_capacity: 16                 # frames held between DDS and the operator; full → DDS flow control holds the writer
  status_period_s: 0.2               # WorkerStatus at least this often (also after every frame)
  health_period_s: 1.0

depth_fit:
  method: auto                       # auto | heisenberg | model | gauss. auto (common/depth/depth_method.hpp):
                                     # model (focus-curve fit, §3.3.4) below 60 planes when the SweepInfo has
                                     # distances (the optics are the `optics:` block, defaults when absent), else
                                     # heisenberg (argmax + σ², §3.2.1). An explicit model/gauss on a sweep without
                                     # distances refuses that sweep (counted, last_error, no DepthMap)
  # model:                           # model method options (FocusCurveFitOptions), e.g. kernel: normal|lognormal
  # calibration_file: cal.yaml       # `focusdepth calibrate` output (relative to this file): its optics and,
                                     # for the model, its measured focus_response replace the built-in kernel
  threshold: auto                    # auto (the default: each curve needs one compact peak well above its floor,
                                     # a rule without constants per optics, PSF or exposure; the model and gauss
                                     # pre-select by σ² <= 0.3 under it) | none | fixed:V | variable:A,B on the σ²
                                     # (flat curve = 1); any threshold also rejects end-plane peaks (cut-off
                                     # curves: beyond the sweep)
  reject_end_peaks: true             # with a threshold (the model also before fitting: model.reject_end_peaks)
  refine: true                       # sub-plane Gaussian peak in diopters
  threads: 2                         # Heisenberg's finish and last fold over rows on this many threads (the
                                     # model's fit has model.threads); results do not depend on it
  sweep_timeout_s: 2.0               # a sweep not complete this long after its first sign of life → incomplete
  max_sweeps_in_flight: 16          # a memory guard (~3 MB a sweep): beyond, the oldest is finished incomplete
  max_pending_measures: 256          # measures held while their SweepInfo is on its way
  png_dir: ""                        # colour depth maps (depth_NNNNNN.png) here when set; the demo passes out/
  health_period_s: 1.0

brake_monitor:
  roi_x0: 0.25                       # region of interest, fractions of the map (x to the right, y down)
  roi_y0: 0.3
  roi_x1: 0.75
  roi_y1: 0.8                        # the bottom fifth is road surface, not an obstacle
  min_pixels: 150                    # an obstacle is the nearest depth at least this many ROI pixels reach …
  outlier_fraction: 0.02             # … or this fraction of the valid ROI pixels, whichever is more
  min_confidence: 0.0
  max_range_m: 9.5                   # the sweep ends at 10 m: a depth beyond this is far (free), never an obstacle
  min_observed_fraction: 0.25        # CLEAR needs this much of the ROI seen free (beyond the warning distance or
                                     # +inf, beyond the sweep); less is WARN "blind"
  blind_timeout_s: 1.0               # blind this long without a break → FAULT
  reaction_time_s: 0.3               # stopping distance = v·t + v²/(2a) + margin (automated: no driver)
  deceleration_mps2: 7.5
  margin_m: 1.0
  warn_lead_s: 1.0                   # WARN this much travel time before BRAKE
  depth_deadline_s: 1.5              # FAULT when no usable DepthMap for this long (also the DDS deadline requested)
  startup_grace_s: 15.0              # first DepthMap due this long after start
  max_capture_age_s: 1.0             # FAULT for a map whose first frame is older (stamp_ns − latency_s)
  min_frames_fraction: 0.75          # FAULT for a map made from fewer of its sweep's planes
  vehicle_timeout_s: 1.0             # FAULT when the speed is older than this (by arrival and by its stamp)
  min_speed_mps: -15.0               # a VehicleState outside these is implausible → FAULT, counted
  max_speed_mps: 70.0
  max_abs_accel_mps2: 20.0
  max_future_stamp_s: 0.1            # a stamp further ahead of this host's clock is wrong → FAULT
  check_period_s: 0.02
  health_period_s: 1.0
  print_decisions: true              # one line per decision on stdout

camera:                              # the camera acquisition drives through Aravis; here fake_camera serves it
  device: 127.0.0.1                  # an IP address is opened directly (no discovery broadcast); or an Aravis id
  pixel_format: MONO8                # MONO8 | MONO10 | MONO12 | MONO16 | MONO10P | MONO12P | MONO10_PACKED | MONO12_PACKED | BAYER_RG8 | BAYER_GR8 | BAYER_GB8 | BAYER_BG8
  width: 640
  height: 480
  exposure_us: 1000
  gain_db: 0
  trigger: software                  # one frame per plane, after the lens settled (free_run needs frame_rate_hz)
  buffer_count: 8
  timeout_ms: 500                    # no frame this long after the trigger = a late frame (retried, then abort)
  # GigE Vision only (skipped for a USB3 Vision camera):
  # packet_size: 1500                # stream packet bytes (576..16384); absent = negotiated with test packets
  packet_resend: true                # ask the camera again for a missing packet
  # A camera that vanishes (control lost, a failed trigger, or this many frameless grabs in a row) is reported
  # (ServiceHealth FAILED), the sweep in progress aborted, and reopened with a doubling delay; then sweeps resume.
  lost_after_timeouts: 3
  reopen_period_ms: 200
  reopen_max_period_ms: 5000

acquisition:
  mode: stepped                      # stepped: set, settle, trigger per plane | continuous: the lens runs its triangle
                                     # over the sweep's focal-power range, the camera free (camera.trigger: free_run,
                                     # frame_rate_hz), each rising ramp one sweep of the frames' own focal powers
  period_ms: 400                     # continuous: the triangle's full cycle (one sweep per cycle)
  lag_ms: 0.0                        # continuous: the lens behind its drive signal (+ any frame-stamp offset)
  frame_stamp: camera                # continuous: exposure start from the camera's stamp (host-synchronised clock,
                                     # as fake_camera's) | system (arrival at the host minus the exposure)
  min_ramp_frames: 5                 # continuous: a ramp with fewer frames is no sweep
  ramps: rising                      # continuous: rising (a sweep per cycle) | both (falling ramps too: two)
  sweeps: 0                          # 0 = until stopped (acquisition --sweeps N overrides)
  sweep_interval_ms: 0               # start-to-start; 0 = back to back
  lens_timeout_ms: 200               # LensCommand → settled LensState, else the command again …
  lens_retries: 1                    # … this many times, then the sweep is aborted and reported
  power_tolerance_dpt: 0.05          # applied vs target focal power
  grab_retries: 1
  min_workers: 1                     # focus workers alive before the first sweep (later sweeps need one)
  worker_timeout_ms: 1000            # a worker silent this long is dropped; its frames go to another
  worker_status_period_ms: 200       # = focus_measure.status_period_s
  keep_sweeps: 2                     # sweeps whose frames are kept for resending
  health_period_s: 1.0

scene:                               # fake_camera: the simulated world it renders, and serves on camera.device
  file: ../scenes/approaching_obstacle.yaml
  clock: first-frame                 # scene time from the first frame (start = from fake_camera's start)
  trigger_frequency_hz: 1000         # how often the fake camera polls its software trigger
  vehicle_rate_hz: 20                # VehicleState (speed = the scene's approach speed)
  lens_lag_ms: 0                     # continuous sweep: the simulated lens follows its triangle this late
