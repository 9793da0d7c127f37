#pragma once
// What every service's main shares, so each main is only its own wiring: `--config FILE` plus named options
// (program/program_main.hpp's command line: --help, --version, --log-level, "--config=F", bad values named),
// SIGINT/SIGTERM turned into a stop flag, the deployment loaded (top-level sections checked) with its `dds:`
// section, and failures mapped to exit codes — 2 for a bad command line or configuration (InputError), 3 for a
// device fault, 1 otherwise, after one "NAME: message" error line (program/log.hpp). The body tells systemd
// (ctx.notifier, a no-op outside it) READY=1 once it is ready and STOPPING=1 when it stops.
#include <csignal>
#include <functional>
#include <string>
#include <vector>

#include "config/yaml_section.hpp"
#include "dds/dds_settings.hpp"
#include "program/command_line.hpp"
#include "program/service_notifier.hpp"

namespace focusdepth {

struct ServiceOption {
  std::string flag;         // e.g. "--worker-id"
  std::string value_name;   // e.g. "K", for the usage line
  bool required = false;    // else optional
};

struct ServiceContext {
  YamlSection& deployment;                        // the whole file; take your own section(s) from it
  const DdsSettings& dds;
  const CommandLine& args;                        // the options given: args.value("--png-dir"), args.int_value(...)
  const volatile std::sig_atomic_t& stop;         // set by SIGINT/SIGTERM; pass to the node's spin()
  ServiceNotifier& notifier;                      // $NOTIFY_SOCKET's systemd: ready(), stopping(), the watchdog
};

// Runs `body` and returns the process's exit code. `name` prefixes every message ("depth_fit: ...").
int run_service(const std::string& name, int argc, char** argv, const std::vector<ServiceOption>& options,
                const std::function<void(ServiceContext&)>& body);

}  // namespace focusdepth
