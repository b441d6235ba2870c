#include "service_main.h"

#include <cstdio>
#include <vector>

#include "bad_input.h"
#include "curve.h"
#include "endpoint.h"
#include "request_gate.h"
#include "serve.h"
#include "stop_signal.h"
#include "version.h"

namespace cosim::transport {

namespace {

constexpr int kExitDone = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 3;

struct ServiceCommandLine {
  bool help = false;
  bool version = false;
  std::string scene;
  std::string endpoint;
  std::string run_folder;
  std::vector<std::string> overrides;
  bool stop_with_parent = false;
  bool allow_unstable = false;
};

void print_usage(const std::string& program) {
  std::printf(
      "usage: %s --scene FILE [--set path=value]... --endpoint ENDPOINT --run-folder DIR\n"
      "       %s --version\n"
      "\n"
      "Serves one side of a co-simulation to the orchestrator; scripts/cosim starts it.\n"
      "\n"
      "--scene FILE          the scene, as the orchestrator runs it\n"
      "--set path=value      the same overrides as the orchestrator (the scene digests must "
      "match)\n"
      "--grain-engine NAME   same as --set grains.engine=NAME\n"
      "--endpoint ENDPOINT   where to listen: ipc://PATH, or tcp://HOST:PORT (HOST is the bind\n"
      "                      address; tcp://:PORT binds %s). The heartbeat goes to\n"
      "                      ipc://PATH.heartbeat or to PORT+1.\n"
      "--run-folder DIR      where this service writes its outputs and checkpoints (the\n"
      "                      orchestrator's run folder; requests name no paths)\n"
      "--stop-with-parent    stop (as on SIGTERM) when the parent process ends\n"
      "--allow-unstable      as the orchestrator's: the stability guard only warns\n"
      "\n"
      "Stops after the orchestrator's Finish, or on SIGTERM/SIGINT. With %s set in its\n"
      "environment, it serves only requests that carry that session token; with %s\n"
      "and %s (Z85 keys), its sockets are CURVE servers that admit that client key only.\n"
      "Exit codes: 0 done, 2 bad input, 3 failure.\n",
      program.c_str(), program.c_str(), kDefaultBindAddress, kSessionTokenVariable,
      kCurveSecretKeyVariable, kCurveClientKeyVariable);
}

ServiceCommandLine parse(int argc, char** argv) {
  ServiceCommandLine cl;
  const std::vector<std::string> args(argv + 1, argv + argc);
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* flag) {
      if (i + 1 >= args.size()) throw BadInput(std::string(flag) + " needs a value");
      if (args[i + 1].empty()) throw BadInput(std::string(flag) + ": the value is empty");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      cl.help = true;
      return cl;
    } else if (a == "--version") {
      cl.version = true;
      return cl;
    } else if (a == "--scene") {
      cl.scene = value("--scene");
    } else if (a == "--set") {
      cl.overrides.push_back(value("--set"));
    } else if (a.rfind("--set=", 0) == 0) {
      if (a.size() == 6) throw BadInput("--set: the value is empty");
      cl.overrides.push_back(a.substr(6));
    } else if (a == "--grain-engine") {
      cl.overrides.push_back("grains.engine=" + value("--grain-engine"));
    } else if (a == "--endpoint") {
      cl.endpoint = value("--endpoint");
    } else if (a == "--run-folder") {
      cl.run_folder = value("--run-folder");
    } else if (a == "--stop-with-parent") {
      cl.stop_with_parent = true;
    } else if (a == "--allow-unstable") {
      cl.allow_unstable = true;
    } else {
      throw BadInput("unexpected argument " + a + " (see --help)");
    }
  }
  if (cl.scene.empty()) throw BadInput("no scene given (--scene FILE)");
  if (cl.endpoint.empty()) throw BadInput("no endpoint given (--endpoint ENDPOINT)");
  try {
    check_endpoint(cl.endpoint);
  } catch (const BadInput& e) {
    throw BadInput(std::string("--endpoint: ") + e.what());
  }
  if (cl.run_folder.empty()) throw BadInput("no run folder given (--run-folder DIR)");
  return cl;
}

}  // namespace

int service_main(int argc, char** argv, const std::string& role, const CoreFactory& make_core) {
  const std::string program = role + "_service";
  try {
    const ServiceCommandLine cl = parse(argc, argv);
    if (cl.help) {
      print_usage(program);
      return kExitDone;
    }
    if (cl.version) {
      std::printf("%s\n", version_line().c_str());
      return kExitDone;
    }
    if (cl.stop_with_parent) {
      install_stop_signal_handlers();
      stop_with_parent();
    }
    // Warnings are the orchestrator's to print: it loads the same scene.
    std::vector<std::string> warnings;
    const LoadedScene loaded =
        load_scene(cl.scene, cl.overrides, &warnings,
                   cl.allow_unstable ? GuardPolicy::kWarn : GuardPolicy::kRefuse);
    std::unique_ptr<ServiceCore> core;
    ServeOptions options;
    options.role = role;
    options.session_token = take_session_token_from_environment();
    options.curve = take_curve_server_keys_from_environment();
    serve(
        [&]() -> ServiceCore& {
          core = make_core(loaded, cl.run_folder);
          return *core;
        },
        cl.endpoint, options);
    return kExitDone;
  } catch (const BadInput& e) {
    std::fprintf(stderr, "%s: error: %s\n", program.c_str(), e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", program.c_str(), e.what());
    return kExitFailure;
  }
}

}  // namespace cosim::transport
