#include "fake_camera/fake_camera_link.hpp"

#include <cmath>
#include <stdexcept>

#include "dds/stamp.hpp"

namespace focusdepth {

FakeCameraLink::FakeCameraLink(const DdsSettings& settings, SceneCamera& camera)
    : camera_(camera), participant_(settings, "fake_camera") {
  vehicle_ = participant_.make_writer<msg::VehicleState>();
  lens_ = participant_.make_reader<msg::LensState>([this](const msg::LensState& s) { on_lens_state(s); });
  commands_ = participant_.make_reader<msg::LensCommand>(
      [this](const msg::LensCommand& c) { camera_.lens_commanded(c.sweep_id(), c.plane_index()); });
}

FakeCameraLink::~FakeCameraLink() {
  commands_.reset();  // no callback after this
  lens_.reset();
  vehicle_.reset();
}

void FakeCameraLink::on_lens_state(const msg::LensState& state) {
  // A failed command leaves the lens where it was; the image follows what the lens did, not what was asked.
  if (state.status() == msg::LENS_OK && state.drive() == msg::LENS_DRIVE_TRIANGLE) {
    try {
      camera_.set_waveform(TriangleSweep(state.low_dpt(), state.high_dpt(), state.period_s(),
                                         static_cast<double>(state.wave_origin_ns()) * 1e-9));
      ++applied_;
    } catch (const std::invalid_argument&) {
      ++ignored_;  // a waveform no lens could run: keep what the lens did before
    }
    return;
  }
  if (state.status() == msg::LENS_OK) camera_.set_waveform(std::nullopt);  // a stepped command ends the triangle
  if (state.status() != msg::LENS_OK || !std::isfinite(state.applied_power_dpt())) {
    ++ignored_;
    camera_.lens_state(state.sweep_id(), state.plane_index(), std::nullopt);
    return;
  }
  camera_.lens_state(state.sweep_id(), state.plane_index(), state.applied_power_dpt());
  ++applied_;
}

void FakeCameraLink::publish_vehicle_state() {
  msg::VehicleState v;
  v.stamp_ns(stamp_now_ns());
  v.speed_mps(camera_.approach_speed_mps());
  v.accel_mps2(0.0);
  vehicle_->publish(v);
}

}  // namespace focusdepth
