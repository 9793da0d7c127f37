// The deployment loader rejects an unknown top-level section, naming the file and the key, and hands out the rest.
#include <gtest/gtest.h>

#include "config/deployment_file.hpp"

namespace focusdepth {
namespace {

TEST(DeploymentFile, KnownSectionsPass) {
  YamlSection root = deployment_from_string("dds:\n  domain_id: 3\nlens_control:\n  device: /dev/null\n", "dep.yaml");
  YamlSection dds = root.section("dds", true);
  EXPECT_EQ(dds.require<int>("domain_id"), 3);
}

TEST(DeploymentFile, UnknownSectionNamesFileLineAndKey) {
  try {
    deployment_from_string("dds:\n  domain_id: 3\nlens_contrl:\n  device: x\n", "dep.yaml");
    FAIL() << "an unknown section was accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("dep.yaml:3"), std::string::npos) << m;
    EXPECT_NE(m.find("lens_contrl"), std::string::npos) << m;
    EXPECT_NE(m.find("unknown top-level section"), std::string::npos) << m;
  }
}

TEST(DeploymentFile, TheShippedDeploymentLoads) {
  YamlSection root = load_deployment(std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/config/local.yaml");
  EXPECT_TRUE(root.has("dds"));
  EXPECT_TRUE(root.has("lens_control"));
}

}  // namespace
}  // namespace focusdepth
