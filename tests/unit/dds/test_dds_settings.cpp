// The `dds:` section: paths resolve against the YAML's folder, the environment overrides, bad values are named.
#include <gtest/gtest.h>

#include <cstdlib>

#include "dds/dds_settings.hpp"

namespace focusdepth {
namespace {

const std::string kDeploy = std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/config/x.yaml";

DdsSettings from(const std::string& yaml) {
  YamlSection s = YamlSection::from_string(yaml, kDeploy);
  return DdsSettings::from_yaml(s);
}

std::string error_of(const std::string& yaml) {
  try {
    from(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

struct EnvGuard {  // the overrides must not leak into other tests
  ~EnvGuard() {
    unsetenv("FOCUSDEPTH_DDS_PROFILE");
    unsetenv("FOCUSDEPTH_DDS_DOMAIN");
    unsetenv("FOCUSDEPTH_DDS_PARTICIPANT_PROFILE");
    unsetenv("FOCUSDEPTH_DDS_SECURITY");
    unsetenv("FOCUSDEPTH_DDS_SECURITY_DIR");
    unsetenv("FOCUSDEPTH_DDS_NAMING");
    unsetenv("FOCUSDEPTH_DDS_ZERO_COPY");
  }
};

TEST(DdsSettings, ResolvesTheProfileNextToTheDeployment) {
  EnvGuard guard;
  const DdsSettings s = from("profile_file: ../dds/loopback.xml\ndomain_id: 7\n");
  EXPECT_EQ(s.profile_file, std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/dds/loopback.xml");
  EXPECT_EQ(s.domain_id, 7);
  EXPECT_EQ(s.profile_name(), "focusdepth_loopback");
  EXPECT_EQ(from("profile_file: ../dds/local.xml\nparticipant_profile: mine\n").profile_name(), "mine");
}

TEST(DdsSettings, EnvironmentOverridesFileAndDomain) {
  EnvGuard guard;
  setenv("FOCUSDEPTH_DDS_PROFILE", (std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/dds/cross_host.xml").c_str(), 1);
  setenv("FOCUSDEPTH_DDS_DOMAIN", "42", 1);
  const DdsSettings s = from("profile_file: ../dds/local.xml\nparticipant_profile: mine\n");
  EXPECT_EQ(s.domain_id, 42);
  EXPECT_EQ(s.profile_name(), "focusdepth_cross_host") << "a new file brings its own profile name";
  setenv("FOCUSDEPTH_DDS_DOMAIN", "300", 1);
  EXPECT_THROW(from("profile_file: ../dds/local.xml\n"), ConfigError);
}

TEST(DdsSettings, BadValuesAreNamed) {
  EnvGuard guard;
  EXPECT_NE(error_of("domain_id: 3\n").find("profile_file"), std::string::npos);
  EXPECT_NE(error_of("profile_file: ../dds/nope.xml\n").find("nope.xml not found"), std::string::npos);
  EXPECT_NE(error_of("profile_file: ../dds/local.xml\ndomain_id: 500\n").find("domain_id"), std::string::npos);
  EXPECT_NE(error_of("profile_file: ../dds/local.xml\ntransport: shm\n").find("transport"), std::string::npos);
}

TEST(DdsSettings, SecurityBlockResolvesItsFolderNextToTheDeployment) {
  EnvGuard guard;
  const DdsSettings off = from("profile_file: ../dds/local.xml\n");
  EXPECT_FALSE(off.security.enabled);
  const DdsSettings s =
      from("profile_file: ../dds/local.xml\nsecurity:\n  enabled: true\n  dir: ../../out/pki\n  identity: ecu7\n");
  EXPECT_TRUE(s.security.enabled);
  EXPECT_EQ(s.security.dir, std::string(FOCUSDEPTH_SOURCE_DIR) + "/out/pki");
  EXPECT_EQ(s.security.identity, "ecu7");
  EXPECT_NE(error_of("profile_file: ../dds/local.xml\nsecurity:\n  enabled: true\n").find("security.dir"),
            std::string::npos);
  EXPECT_NE(error_of("profile_file: ../dds/local.xml\nsecurity:\n  enable: true\n").find("enable"),
            std::string::npos);
}

TEST(DdsSettings, SecurityEnvironmentTurnsItOffOrGivesTheFolder) {
  EnvGuard guard;
  const std::string yaml = "profile_file: ../dds/local.xml\nsecurity:\n  enabled: true\n  dir: pki\n";
  setenv("FOCUSDEPTH_DDS_SECURITY", "off", 1);
  EXPECT_FALSE(from(yaml).security.enabled);
  setenv("FOCUSDEPTH_DDS_SECURITY", "sometimes", 1);
  EXPECT_NE(error_of(yaml).find("FOCUSDEPTH_DDS_SECURITY"), std::string::npos);
  unsetenv("FOCUSDEPTH_DDS_SECURITY");
  setenv("FOCUSDEPTH_DDS_SECURITY_DIR", "/etc/focusdepth/security", 1);
  const DdsSettings s = from("profile_file: ../dds/local.xml\n");
  EXPECT_TRUE(s.security.enabled);
  EXPECT_EQ(s.security.dir, "/etc/focusdepth/security");
}

TEST(DdsSettings, NamingFromTheFileOrTheEnvironment) {
  EnvGuard guard;
  EXPECT_EQ(from("profile_file: ../dds/local.xml\n").naming, DdsNaming::native);
  EXPECT_EQ(from("profile_file: ../dds/local.xml\nnaming: ros2\n").naming, DdsNaming::ros2);
  EXPECT_NE(error_of("profile_file: ../dds/local.xml\nnaming: ros\n").find("naming"), std::string::npos);
  setenv("FOCUSDEPTH_DDS_NAMING", "ros2", 1);
  EXPECT_EQ(from("profile_file: ../dds/local.xml\nnaming: native\n").naming, DdsNaming::ros2);
  setenv("FOCUSDEPTH_DDS_NAMING", "dds", 1);
  EXPECT_NE(error_of("profile_file: ../dds/local.xml\n").find("FOCUSDEPTH_DDS_NAMING"), std::string::npos);
}

TEST(DdsSettings, ZeroCopyIsOffUnlessTheFileOrTheEnvironmentSaysOn) {
  EnvGuard guard;
  EXPECT_FALSE(from("profile_file: ../dds/local.xml\n").zero_copy);
  EXPECT_TRUE(from("profile_file: ../dds/local.xml\nzero_copy: true\n").zero_copy);
  setenv("FOCUSDEPTH_DDS_ZERO_COPY", "off", 1);
  EXPECT_FALSE(from("profile_file: ../dds/local.xml\nzero_copy: true\n").zero_copy);
  setenv("FOCUSDEPTH_DDS_ZERO_COPY", "on", 1);
  EXPECT_TRUE(from("profile_file: ../dds/local.xml\n").zero_copy);
  setenv("FOCUSDEPTH_DDS_ZERO_COPY", "yes", 1);
  EXPECT_NE(error_of("profile_file: ../dds/local.xml\n").find("FOCUSDEPTH_DDS_ZERO_COPY"), std::string::npos);
}

// Data sharing bypasses DDS Security's protection: the two are refused together, with both named.
TEST(DdsSettings, ZeroCopyWithSecurityIsRefused) {
  EnvGuard guard;
  const std::string yaml = "profile_file: ../dds/local.xml\nzero_copy: true\nsecurity:\n  enabled: true\n  dir: pki\n";
  const std::string error = error_of(yaml);
  EXPECT_NE(error.find("zero_copy"), std::string::npos) << error;
  EXPECT_NE(error.find("DDS Security"), std::string::npos) << error;
  setenv("FOCUSDEPTH_DDS_SECURITY", "off", 1);
  EXPECT_TRUE(from(yaml).zero_copy);
}

}  // namespace
}  // namespace focusdepth
