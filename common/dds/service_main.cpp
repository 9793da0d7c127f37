#include "dds/service_main.hpp"

#include <cstdio>

#include "config/config_error.hpp"
#include "config/deployment_file.hpp"
#include "program/standard_options.hpp"
#include "program/stop_signal.hpp"

namespace focusdepth {
namespace {

std::string usage(const std::string& name, const std::vector<ServiceOption>& options) {
  std::string u = "usage: " + name + " --config FILE";
  for (const auto& o : options) {
    const std::string item = o.flag + " " + o.value_name;
    u += o.required ? " " + item : " [" + item + "]";
  }
  return u;
}

}  // namespace

int run_service(const std::string& name, int argc, char** argv, const std::vector<ServiceOption>& options,
                const std::function<void(ServiceContext&)>& body) {
  if (const auto code = answer_standard_option(name, argc, argv, usage(name, options))) return *code;
  stop_on_signals();
  std::map<std::string, std::string> given;
  bool bad = argc % 2 == 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    bool known = flag == "--config";
    for (const auto& o : options) known = known || o.flag == flag;
    if (!known || given.count(flag)) bad = true;
    given[flag] = argv[i + 1];
  }
  for (const auto& o : options)
    if (o.required && !given.count(o.flag)) bad = true;
  if (bad || !given.count("--config")) {
    std::fprintf(stderr, "%s\n", usage(name, options).c_str());
    return 2;
  }
  try {
    YamlSection deployment = load_deployment(given.at("--config"));
    YamlSection dds_section = deployment.section("dds", true);
    const DdsSettings dds = DdsSettings::from_yaml(dds_section);
    ServiceNotifier notifier = ServiceNotifier::from_environment(name);
    ServiceContext context{deployment, dds, given, stop_flag(), notifier};
    body(context);
  } catch (const Error& e) {  // bad input 2, a device fault 3 (program/error.hpp)
    std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
    return e.exit_status();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
    return 1;
  }
  return 0;
}

}  // namespace focusdepth
