#pragma once
// fake_camera's DDS side. It follows the lens (LensCommand: the lens moves; LensState: the applied focal power sets
// the rendered focal plane) and,
// since it owns the simulated world, publishes VehicleState: the ego vehicle closing on the scene at the scene's
// approach speed.
#include <atomic>
#include <cstdint>
#include <memory>

#include "dds/participant.hpp"
#include "fake_camera/scene_camera.hpp"

namespace focusdepth {

class FakeCameraLink {
 public:
  FakeCameraLink(const DdsSettings& settings, SceneCamera& camera);
  ~FakeCameraLink();

  void publish_vehicle_state();
  std::uint64_t lens_states_applied() const { return applied_.load(); }
  std::uint64_t lens_states_ignored() const { return ignored_.load(); }

 private:
  void on_lens_state(const msg::LensState& state);

  SceneCamera& camera_;
  std::atomic<std::uint64_t> applied_{0}, ignored_{0};
  DdsParticipant participant_;  // before the endpoints: destroyed after them
  std::unique_ptr<Writer<msg::VehicleState>> vehicle_;
  std::unique_ptr<Reader<msg::LensState>> lens_;
  std::unique_ptr<Reader<msg::LensCommand>> commands_;
};

}  // namespace focusdepth
