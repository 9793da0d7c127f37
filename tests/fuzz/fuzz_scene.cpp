// A simulator scene file (focusdepth render, fake_camera): Scene::load, textures relative to its folder.
#include "fuzz_support.hpp"
#include "sim/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace focusdepth;
  static fuzz::InputFile file("scene.yaml");
  const std::string& path = file.write(data, size);
  fuzz::refuse_or_accept([&] {
    Scene s = Scene::load(path);
    (void)s.focal_length_px();
    for (const SceneLayer& l : s.layers) (void)l.nearest_distance_m();
  });
  return 0;
}
