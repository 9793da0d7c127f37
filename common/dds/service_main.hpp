#pragma once
// What every service's main shares, so each main is only its own wiring: `--config FILE` plus named options,
// SIGINT/SIGTERM turned into a stop flag, the deployment loaded (top-level sections checked) with its `dds:`
// section, --help/--version answered (exit 0), and failures mapped to exit codes — 2 for a bad command line or
// configuration (InputError), 1 otherwise. The body tells systemd (ctx.notifier, a no-op outside it) READY=1 once it is
// ready and STOPPING=1 when it stops.
#include <csignal>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "config/yaml_section.hpp"
#include "dds/dds_settings.hpp"
#include "program/service_notifier.hpp"

namespace focusdepth {

struct ServiceOption {
  std::string flag;         // e.g. "--worker-id"
  std::string value_name;   // e.g. "K", for the usage line
  bool required = false;
};

struct ServiceContext {
  YamlSection& deployment;                        // the whole file; take your own section(s) from it
  const DdsSettings& dds;
  const std::map<std::string, std::string>& options;  // flag → value, for the options given
  const volatile std::sig_atomic_t& stop;         // set by SIGINT/SIGTERM; pass to the node's spin()
  ServiceNotifier& notifier;                      // $NOTIFY_SOCKET's systemd: ready(), stopping(), the watchdog
};

// Runs `body` and returns the process's exit code. `name` prefixes every message ("depth_fit: ...").
int run_service(const std::string& name, int argc, char** argv, const std::vector<ServiceOption>& options,
                const std::function<void(ServiceContext&)>& body);

}  // namespace focusdepth
