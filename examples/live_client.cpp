// A lock-step client of tacksim serve in C++ (docs/live.md): only ZeroMQ (cppzmq) and JSON
// (nlohmann), nothing of tacksim's, as a lab's own program would be. It resets the pool, holds a
// heading with set-points every 25 ms of sim time, and prints the last state's time, outcome and
// true pose (x y z roll pitch yaw, shortest round-trip text: the bits trajectory.csv has).
//
//   tacksim serve scenes/testbed.yaml --lockstep --bind tcp://127.0.0.1:5555 &
//   build/examples/live_client tcp://127.0.0.1:5555 45 60 0

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <zmq.hpp>

using Json = nlohmann::json;

// one request, its reply; exits on an error reply or no reply in 30 s.
Json Ask(zmq::socket_t& s, const Json& request) {
  s.send(zmq::buffer(request.dump()), zmq::send_flags::none);
  zmq::message_t reply;
  if (!s.recv(reply)) {
    std::cerr << "live_client: no reply in 30 s\n";
    std::exit(1);
  }
  Json j = Json::parse(reply.to_string());
  if (j["type"] == "error") {
    std::cerr << "live_client: " << j["error"].get<std::string>() << "\n";
    std::exit(1);
  }
  return j;
}

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: live_client ENDPOINT HEADING_DEG DURATION_S SEED\n";
    return 2;
  }
  const std::string endpoint = argv[1];
  const double heading_deg = std::atof(argv[2]), duration_s = std::atof(argv[3]);
  const long seed = std::atol(argv[4]);
  const double heading_rad = heading_deg * (M_PI / 180.0);
  zmq::context_t ctx;
  zmq::socket_t s(ctx, zmq::socket_type::req);
  s.set(zmq::sockopt::rcvtimeo, 30000);
  s.set(zmq::sockopt::linger, 0);
  s.connect(endpoint);
  // as tacksim hold starts: on the held heading, for the run's length.
  Json st = Ask(
      s, {{"v", 1},
          {"type", "reset"},
          {"seed", seed},
          {"overrides", {{"start.heading_deg", heading_deg}, {"episode.timeout_s", duration_s}}}});
  while (!st["done"].get<bool>())
    st = Ask(s, {{"v", 1}, {"type", "step"}, {"heading_rad", heading_rad}, {"duration_s", 0.025}});
  const Json& p = st["pose"];
  std::cout << st["t"].dump() << " " << st["outcome"].get<std::string>();
  for (const char* k : {"x", "y", "z", "roll", "pitch", "yaw"}) std::cout << " " << p[k].dump();
  std::cout << "\n";
  return 0;
}
