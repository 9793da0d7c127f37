#pragma once
// Where the data files a program ships with are (DDS profiles, scenes, deployments: deploy/{dds,scenes,config} of
// the repository): installed, <prefix>/share/focusdepth beside <prefix>/bin of the running executable; in the build
// tree, which has no share/ beside its executables, deploy/ of the source tree it was built from.
#include <string>

namespace focusdepth {

// The folder holding dds/, scenes/ and config/.
std::string data_dir();

// data_dir()/relative, e.g. data_file("scenes/checkerboard.yaml").
std::string data_file(const std::string& relative);

}  // namespace focusdepth
