// The frame decoder, on any bytes: a Request and a Reply, as a service and
// the orchestrator read them. Refusing is fine; crashing is not.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "cosim.pb.h"
#include "frame.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = cosim::fuzz::seed_folder();
  if (dir == nullptr) return 0;
  std::filesystem::create_directories(dir);
  cosim::wire::Request hello;
  hello.mutable_hello()->set_protocol_version(cosim::wire::PROTOCOL_CURRENT);
  hello.mutable_hello()->set_scene_digest("0123456789abcdef");
  cosim::wire::Request step;
  step.mutable_step()->set_step(3);
  step.mutable_step()->mutable_bodies()->add_id(1);
  step.mutable_step()->mutable_bodies()->add_x(0.5);
  cosim::wire::Reply reply;
  reply.mutable_error()->set_message("refused");
  const std::vector<const google::protobuf::MessageLite*> seeds = {&hello, &step, &reply};
  int k = 0;
  for (const google::protobuf::MessageLite* message : seeds) {
    zmq::message_t frame;
    cosim::transport::encode_frame(*message, frame);
    cosim::fuzz::write_file(std::filesystem::path(dir) / ("seed_" + std::to_string(k++)),
                            std::string_view(frame.data<char>(), frame.size()));
  }
  std::exit(0);
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  cosim::wire::Request request;
  (void)cosim::transport::decode_frame(data, size, request);
  cosim::wire::Reply reply;
  (void)cosim::transport::decode_frame(data, size, reply);
  return 0;
}
