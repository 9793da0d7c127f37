#include "dds/service_main.hpp"

#include "config/config_error.hpp"
#include "config/deployment_file.hpp"
#include "program/log.hpp"
#include "program/program_main.hpp"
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
  std::vector<OptionSpec> specs = {{"--config", true}};
  for (const auto& o : options) specs.push_back({o.flag, true});
  return run_program(name, argc, argv, usage(name, options), specs, [&](const CommandLine& args) {
    args.expect_positional(0, "");
    for (const auto& o : options)
      if (o.required) args.required(o.flag);
    const std::string config = args.required("--config");
    stop_on_signals();
    YamlSection deployment = load_deployment(config);
    log_debug(name, ": deployment ", config);
    YamlSection dds_section = deployment.section("dds", true);
    const DdsSettings dds = DdsSettings::from_yaml(dds_section);
    ServiceNotifier notifier = ServiceNotifier::from_environment(name);
    ServiceContext context{deployment, dds, args, stop_flag(), notifier};
    body(context);
    return 0;
  });
}

}  // namespace focusdepth
