// What every service executable does, so that each main.cpp stays a thin
// adapter: parse `--scene FILE [--set path=value]... --endpoint ENDPOINT
// --run-folder DIR`,
// load the scene, build the service's core, serve it until Finish or a stop
// signal. Exit codes: 0 done, 2 bad input, 3 failure.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "scene_loader.h"
#include "service_core.h"

namespace cosim::transport {

using CoreFactory =
    std::function<std::unique_ptr<ServiceCore>(const LoadedScene&, const std::string& run_folder)>;

// `role` is "fluid" or "grain"; the program is called `<role>_service`.
int service_main(int argc, char** argv, const std::string& role, const CoreFactory& make_core);

}  // namespace cosim::transport
