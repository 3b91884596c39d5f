// tacksim serve's cost over its step (docs/live.md): one lock-step step of 25 ms sim time with a
// heading set-point, three ways in one run: the session stepped in process (the step's own
// cost), the request answered in process (plus decoding and the JSON reply), and the round trip
// through a ZeroMQ REQ socket to a server thread, over loopback TCP and over a Unix-domain socket
// (plus the transport). The
// walls are off and the timeout far, so that no reset lands inside the timing.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <future>
#include <string>
#include <thread>
#include <zmq.hpp>

#include "live/server.h"
#include "sim/scene_io.h"

namespace {

using namespace tacksim;
using namespace tacksim::live;

const std::string kStep =
    R"({"v":1,"type":"step","heading_rad":0.7853981633974483,"duration_s":0.025})";

SessionOptions Options() {
  SessionOptions o;
  o.load = [](const std::vector<SceneOverride>& more) {
    std::vector<SceneOverride> all = {{"pool.walls", "false"}, {"episode.timeout_s", "36000"}};
    all.insert(all.end(), more.begin(), more.end());
    return LoadScene(std::string(TACKSIM_SOURCE_DIR) + "/scenes/testbed.yaml", all);
  };
  o.mode = "lockstep";
  return o;
}

void BM_LiveStepInProcess(benchmark::State& state) {
  Session s(Options());
  BoatCommand c;
  c.kind = BoatCommand::Kind::kHeading;
  c.heading_rad = 0.7853981633974483;
  const long steps = s.StepsOf(0.025);
  for (auto _ : state) {
    s.Command(c, 0.0);
    s.Step(steps);
    benchmark::DoNotOptimize(s.episode().state());
  }
}
BENCHMARK(BM_LiveStepInProcess)->Unit(benchmark::kMicrosecond);

void BM_LiveStepAnswered(benchmark::State& state) {
  Session s(Options());
  bool close = false;
  for (auto _ : state) benchmark::DoNotOptimize(Answer(s, kStep, 0.0, &close));
}
BENCHMARK(BM_LiveStepAnswered)->Unit(benchmark::kMicrosecond);

// arg 0: TCP over loopback; 1: a Unix-domain socket (ipc://) in the temporary folder.
std::string EndpointOf(benchmark::State& state, const std::string& name) {
  state.SetLabel(state.range(0) == 0 ? "tcp loopback" : "ipc");
  if (state.range(0) == 0) return "tcp://127.0.0.1:*";
  return "ipc://" + (std::filesystem::temp_directory_path() /
                     ("tacksim-" + name + "-" + std::to_string(::getpid()) + ".sock"))
                        .string();
}

// the timed loop: the step request sent by a REQ client and its reply awaited.
void RoundTrips(benchmark::State& state, const std::string& endpoint) {
  zmq::context_t ctx;
  zmq::socket_t c(ctx, zmq::socket_type::req);
  c.set(zmq::sockopt::linger, 0);
  c.connect(endpoint);
  zmq::message_t reply;
  for (auto _ : state) {
    c.send(zmq::buffer(kStep), zmq::send_flags::none);
    (void)c.recv(reply);
  }
}

void BM_LiveStepOverSocket(benchmark::State& state) {
  Session s(Options());
  std::atomic<bool> stop{false};
  std::promise<std::string> bound;
  ServeOptions o;
  o.bind = EndpointOf(state, "bench");
  o.on_ready = [&bound](const std::vector<std::string>& e) { bound.set_value(e[0]); };
  std::thread server([&] { ServeLockstep(s, o, &stop); });
  RoundTrips(state, bound.get_future().get());
  stop = true;
  server.join();
}
BENCHMARK(BM_LiveStepOverSocket)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();

// the transport's floor: the same message echoed by a bare REP socket in a thread, nothing
// decoded or stepped (arg as above).
void BM_ZmqEchoOverSocket(benchmark::State& state) {
  zmq::context_t ctx;
  zmq::socket_t rep(ctx, zmq::socket_type::rep);
  rep.set(zmq::sockopt::linger, 0);
  rep.bind(EndpointOf(state, "echo"));
  const std::string endpoint = rep.get(zmq::sockopt::last_endpoint);  // before the thread owns it
  std::atomic<bool> stop{false};
  std::thread echo([&] {
    zmq::message_t m;
    while (!stop) {
      zmq::pollitem_t item{rep.handle(), 0, ZMQ_POLLIN, 0};
      if (zmq::poll(&item, 1, std::chrono::milliseconds(100)) == 0) continue;
      (void)rep.recv(m);
      rep.send(m, zmq::send_flags::none);
    }
  });
  RoundTrips(state, endpoint);
  stop = true;
  echo.join();
}
BENCHMARK(BM_ZmqEchoOverSocket)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
