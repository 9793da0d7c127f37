// test_lens_usb's main: umockdev redirects /sys, /dev and usbdevfs ioctls only for a process that has its preload
// library, so the binary re-executes itself through umockdev-wrapper (ctest and gtest discovery run it plainly).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

bool preloaded() {
  const char* preload = std::getenv("LD_PRELOAD");
  return preload && std::strstr(preload, "libumockdev-preload");
}

}  // namespace

int main(int argc, char** argv) {
  // umockdev_in_mock_environment() only turns true once a testbed exists; the preload itself is what we need here.
  if (!preloaded()) {
#if defined(__SANITIZE_ADDRESS__)
    // The preload comes before ASan's runtime in the wrapped process, which ASan refuses unless told it is meant.
    std::string options = "verify_asan_link_order=0";
    if (const char* given = std::getenv("ASAN_OPTIONS")) options += std::string(":") + given;
    ::setenv("ASAN_OPTIONS", options.c_str(), 1);
#endif
    std::vector<char*> args{const_cast<char*>("umockdev-wrapper")};
    args.insert(args.end(), argv, argv + argc);
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    std::perror("test_lens_usb: cannot run umockdev-wrapper");
    return 1;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
