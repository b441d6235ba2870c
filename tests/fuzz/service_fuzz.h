// The request handlers of a service core on raw request bytes, in process,
// through the RequestGate the serve loop puts in front of the core (the path
// real bytes take): each input is a fresh core whose gate has passed a good
// Hello, then up to 16 messages as they would arrive off the wire. A message
// that parses as a Request has what it could do to the machine rather than
// to the core (output labels) pinned, and goes framed; one that does not
// goes to the gate as it is, to be refused.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cosim.pb.h"
#include "frame.h"
#include "fuzz_support.h"
#include "handshake.h"
#include "request_gate.h"
#include "scene_loader.h"
#include "service_core.h"

namespace cosim::fuzz {

inline constexpr size_t kRequestsPerInput = 16;

// Requests name no files: checkpoints and restores go to the core's own run
// folder (the scratch folder). Output labels become file names there; they
// are pinned so that an input cannot fill the scratch folder with files.
inline void pin_labels(wire::Request& request) {
  if (request.body_case() != wire::Request::kStep) return;
  auto* outputs = request.mutable_step()->mutable_outputs();
  if (!outputs->profile_label().empty()) outputs->set_profile_label("fuzz");
  if (!outputs->snapshot_label().empty()) outputs->set_snapshot_label("fuzz");
}

inline wire::Request hello_for(const LoadedScene& loaded, const std::string& engine) {
  wire::Request hello;
  hello.mutable_hello()->set_protocol_version(wire::PROTOCOL_CURRENT);
  hello.mutable_hello()->set_scene_digest(scene_digest(loaded.scene));
  hello.mutable_hello()->set_engine(engine);
  return hello;
}

using CoreMaker = std::function<std::unique_ptr<ServiceCore>(const std::string& folder)>;

inline int run_requests(const CoreMaker& make_core, const std::string& role,
                        const wire::Request& hello, const uint8_t* data, size_t size) {
  const std::string folder = (scratch_folder() / "run").string();
  std::unique_ptr<ServiceCore> core = make_core(folder);
  transport::RequestGate gate(*core, role, "");
  zmq::message_t frame;
  zmq::message_t reply_frame;
  transport::encode_frame(hello, frame);
  (void)gate.answer(frame.data(), frame.size(), reply_frame);
  wire::Reply reply;
  if (!transport::decode_frame(reply_frame.data(), reply_frame.size(), reply).empty() ||
      !reply.has_hello()) {
    std::fprintf(stderr, "fuzz: the harness's own Hello was refused: %s\n",
                 reply.error().message().c_str());
    std::abort();
  }
  wire::Request request;
  for (const auto bytes : split_messages(data, size, kRequestsPerInput)) {
    bool finished = false;
    if (request.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
      pin_labels(request);
      transport::encode_frame(request, frame);
      finished = gate.answer(frame.data(), frame.size(), reply_frame);
    } else {
      finished = gate.answer(bytes.data(), bytes.size(), reply_frame);
    }
    // The serve loop ends after answering a Finish.
    if (finished) break;
  }
  return 0;
}

// Writes `seeds` (each a list of requests) into the seed folder, if asked.
inline void write_seeds_if_asked(const std::vector<std::vector<wire::Request>>& seeds) {
  const char* dir = seed_folder();
  if (dir == nullptr) return;
  std::filesystem::create_directories(dir);
  int k = 0;
  for (const auto& seed : seeds) {
    std::vector<std::string> messages;
    for (const auto& request : seed) messages.push_back(request.SerializeAsString());
    write_file(std::filesystem::path(dir) / ("seed_" + std::to_string(k++)),
               join_messages(messages));
  }
  std::exit(0);
}

inline wire::Request step(int64_t k) {
  wire::Request request;
  request.mutable_step()->set_step(k);
  return request;
}

}  // namespace cosim::fuzz
