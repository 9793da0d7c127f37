# Single-host deployment: every service on this machine, lens and camera simulated (lens_emulator, fake_camera).
# One section per service or concern; each is read by its owner, which rejects unknown keys. The list of
# sections a deployment may have is common/config/deployment_file.cpp.

dds:
  profile_file: ../dds/local.xml     # relative to this file; FOCUSDEPTH_DDS_PROFILE overrides
  domain_id: 0                       # FOCUSDEPTH_DDS_DOMAIN overrides

lens_control:
  device: /dev/ttyACM0               # the Lens Driver's CDC-ACM port; the demo passes the emulator's pty instead
  firmware: auto                     # auto (ask the device) | A | B | C | E | F
  temperature_limits_c: [20.0, 60.0] # lower, upper: required before focal-power mode
  settle_time_s: 0.005               # thesis: 5 ms per plane
  reply_timeout_s: 0.1
  retries: 3                         # per command, on bad CRC / bad echo / short read / timeout
  health_period_s: 1.0               # ServiceHealth heartbeat (and temperature) period
  instance: 0
