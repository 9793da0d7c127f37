#pragma once
// Continuous sweep: the Lens Driver's signal generator runs a triangle in focal power (MwQA mode) while the camera
// runs free, and each frame's focal power comes from its timestamp and the waveform's phase instead of one
// set/settle/trigger handshake per plane. The lens follows the drive signal `lag_s` late, and the sensor integrates
// over the exposure, so a frame saw the mean of the lagged waveform over its exposure.
namespace focusdepth {

class TriangleSweep {
 public:
  // low_dpt < high_dpt, period_s > 0 (a full cycle low → high → low); at origin_s the drive is at low_dpt, rising.
  // Throws std::invalid_argument otherwise.
  TriangleSweep(double low_dpt, double high_dpt, double period_s, double origin_s = 0.0);

  double low_dpt() const { return low_; }
  double high_dpt() const { return high_; }
  double period_s() const { return period_; }
  double origin_s() const { return origin_; }

  // The drive signal at time t_s.
  double power_at(double t_s) const;
  // True on the low → high half of the cycle at t_s.
  bool rising_at(double t_s) const;
  // The exact mean of the drive signal over [start_s, start_s + duration_s] (duration 0: power_at(start_s)).
  double mean_power(double start_s, double duration_s) const;
  // What a frame exposed from exposure_start_s for exposure_s saw with the lens lag_s behind the drive.
  double frame_power(double exposure_start_s, double exposure_s, double lag_s) const;
  // The start of the falling half-cycle (high → low) at or after t_s.
  double next_fall_start_s(double t_s) const;

 private:
  double integral_from_origin(double t_s) const;  // ∫ power from origin_s to t_s

  double low_, high_, period_, origin_;
};

}  // namespace focusdepth
