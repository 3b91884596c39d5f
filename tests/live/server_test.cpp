// live/server: the sockets. Loopback only unless asked; a lock-step server answers every
// message, malformed or not, and goes on serving after a client vanishes; a real-time server
// paces the sim on the wall clock, publishes a frame per capture sample and fails safe on
// silence.

#include "live/server.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <future>
#include <random>
#include <string>
#include <thread>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "sim/scene_io.h"

namespace tacksim::live {
namespace {

using ::testing::HasSubstr;
using Json = nlohmann::json;

const std::string kScenes = std::string(TACKSIM_SOURCE_DIR) + "/scenes/";

SessionOptions Options(const std::string& mode) {
  SessionOptions o;
  o.load = [](const std::vector<SceneOverride>& more) {
    return LoadScene(kScenes + "testbed.yaml", more);
  };
  o.version = "test";
  o.mode = mode;
  return o;
}

TEST(ServerTest, OnlyLoopbackIsServedUnlessAllowed) {
  for (const char* ok : {"tcp://127.0.0.1:5555", "tcp://localhost:1", "tcp://[::1]:65535",
                         "tcp://127.0.0.1:*", "ipc:///tmp/x.sock", "inproc://pool"})
    EXPECT_EQ(EndpointProblem(ok, false), "") << ok;
  for (const char* remote :
       {"tcp://0.0.0.0:5555", "tcp://*:5555", "tcp://192.168.1.4:5555", "tcp://eth0:5555"}) {
    EXPECT_THAT(EndpointProblem(remote, false), HasSubstr("--allow-remote")) << remote;
    EXPECT_EQ(EndpointProblem(remote, true), "") << remote;
  }
  EXPECT_THAT(EndpointProblem("tcp://127.0.0.1:0", false), HasSubstr("port '0'"));
  EXPECT_THAT(EndpointProblem("tcp://127.0.0.1:70000", false), HasSubstr("port '70000'"));
  EXPECT_THAT(EndpointProblem("tcp://127.0.0.1", false), HasSubstr("no port"));
  EXPECT_THAT(EndpointProblem("udp://127.0.0.1:5", false), HasSubstr("expected tcp://"));
  EXPECT_EQ(CommandsEndpoint("tcp://127.0.0.1:5555"), "tcp://127.0.0.1:5556");
  EXPECT_EQ(CommandsEndpoint("tcp://127.0.0.1:*"), "tcp://127.0.0.1:*");
  EXPECT_THROW(CommandsEndpoint("ipc:///tmp/x"), InputError);
  EXPECT_THROW(CommandsEndpoint("tcp://127.0.0.1:65535"), InputError);
}

// a lock-step server on a free loopback port, in a thread; its endpoint once bound.
class LockstepServer {
 public:
  LockstepServer() : session_(Options("lockstep")) {
    std::promise<std::string> bound;
    auto got = bound.get_future();
    ServeOptions o;
    o.bind = "tcp://127.0.0.1:*";
    o.on_ready = [&bound](const std::vector<std::string>& e) { bound.set_value(e[0]); };
    thread_ = std::thread([this, o] { ServeLockstep(session_, o, &stop_); });
    endpoint_ = got.get();
  }
  ~LockstepServer() {
    stop_ = true;
    thread_.join();
  }
  const std::string& endpoint() const { return endpoint_; }

 private:
  Session session_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::string endpoint_;
};

zmq::socket_t Client(zmq::context_t& ctx, const std::string& endpoint) {
  zmq::socket_t s(ctx, zmq::socket_type::req);
  s.set(zmq::sockopt::linger, 0);
  s.set(zmq::sockopt::rcvtimeo, 20000);
  s.connect(endpoint);
  return s;
}

Json Ask(zmq::socket_t& s, const std::string& message) {
  s.send(zmq::buffer(message), zmq::send_flags::none);
  zmq::message_t reply;
  EXPECT_TRUE(s.recv(reply));
  return Json::parse(reply.to_string());
}

TEST(ServerTest, TenThousandMalformedMessagesEachGetAnErrorAndAValidRequestIsStillServed) {
  LockstepServer server;
  zmq::context_t ctx;
  zmq::socket_t c = Client(ctx, server.endpoint());
  const std::string valid = R"({"v":1,"type":"step","heading_rad":0.5,"duration_s":0.025})";
  const std::vector<std::string> templates = {
      valid, R"({"v":1,"type":"reset","seed":3,"overrides":{"wind.blowers[0].speed_mps":2.0}})",
      R"({"v":1,"type":"blower","index":0,"on":false,"speed_mps":3})",
      R"({"v":1,"type":"step","rudder_rad":0.1,"sheet_rad":0.2,"duration_s":0.1})"};
  const std::vector<std::string> wrong_values = {
      "\"x\"", "null",   "true",       "[]", "{}", "1e999", "-1e308", "18446744073709551616",
      "-0",    "1e-320", "\"\\u0000\""};
  std::mt19937_64 rng(20261223);
  int errors = 0;
  for (int i = 0; i < 10000; ++i) {
    std::string m = templates[rng() % templates.size()];
    switch (i % 4) {
      case 0:  // random bytes
        m.assign(rng() % 200, '\0');
        for (char& ch : m) ch = static_cast<char>(rng());
        break;
      case 1:  // truncated
        m.resize(rng() % m.size());
        break;
      case 2: {  // a value of the wrong type or size
        const size_t colon = m.find(':', rng() % m.size());
        if (colon == std::string::npos) {
          m = "{";
          break;
        }
        const size_t end = m.find_first_of(",}", colon);
        m = m.substr(0, colon + 1) + wrong_values[rng() % wrong_values.size()] + m.substr(end);
        break;
      }
      default:  // a flipped byte
        m[rng() % m.size()] = static_cast<char>(rng());
        break;
    }
    const Json reply = Ask(c, m);
    ASSERT_TRUE(reply.contains("type")) << m;
    errors += reply["type"] == "error";
    if (reply["type"] == "state" || reply["type"] == "step" || reply["type"] == "reset") {
      if (reply["done"].get<bool>()) Ask(c, R"({"v":1,"type":"reset"})");
    }
  }
  EXPECT_GT(errors, 9000);  // all but the flipped bytes that left a valid request
  // two parts, and a message over the limit: error replies too.
  c.send(zmq::buffer(std::string("{")), zmq::send_flags::sndmore);
  c.send(zmq::buffer(std::string("}")), zmq::send_flags::none);
  zmq::message_t reply;
  ASSERT_TRUE(c.recv(reply));
  EXPECT_THAT(reply.to_string(), HasSubstr("2 parts"));
  EXPECT_THAT(Ask(c, std::string(kMaxMessageBytes + 1, ' '))["error"].get<std::string>(),
              HasSubstr("the limit is"));
  Ask(c, R"({"v":1,"type":"reset","seed":0})");
  const Json st = Ask(c, valid);
  EXPECT_EQ(st["type"], "step");
  EXPECT_EQ(st["steps"], 6);
}

TEST(ServerTest, AClientThatVanishesMidStepLeavesTheServerToTheNext) {
  LockstepServer server;
  zmq::context_t ctx;
  {
    zmq::socket_t gone = Client(ctx, server.endpoint());
    gone.set(zmq::sockopt::linger, 5000);  // the request is delivered after the close
    gone.send(zmq::buffer(std::string(R"({"v":1,"type":"step","heading_rad":1,"duration_s":30})")),
              zmq::send_flags::none);
  }  // closed before the reply
  zmq::socket_t next = Client(ctx, server.endpoint());
  const Json info = Ask(next, R"({"v":1,"type":"info"})");
  EXPECT_EQ(info["type"], "info");
  const Json st = Ask(next, R"({"v":1,"type":"step","heading_rad":1,"duration_s":1})");
  EXPECT_EQ(st["type"], "step");
  EXPECT_EQ(st["t"], 31.0);  // the vanished client's 30 s were sailed, and this second after them
}

TEST(ServerTest, TheSameRequestsGiveTheSameBytes) {
  std::vector<std::string> replies[2];
  for (auto& out : replies) {
    LockstepServer server;
    zmq::context_t ctx;
    zmq::socket_t c = Client(ctx, server.endpoint());
    for (const std::string m :
         {R"({"v":1,"type":"reset","seed":5})",
          R"({"v":1,"type":"step","heading_rad":1,"duration_s":2})",
          R"({"v":1,"type":"blower","index":2,"on":false})",
          R"({"v":1,"type":"step","rudder_rad":0.2,"sheet_rad":0.5,"duration_s":3})"}) {
      c.send(zmq::buffer(m), zmq::send_flags::none);
      zmq::message_t r;
      ASSERT_TRUE(c.recv(r));
      out.push_back(r.to_string());
    }
  }
  EXPECT_EQ(replies[0], replies[1]);
}

TEST(ServerTest, RealTimePublishesAFramePerCaptureSampleAndFailsSafeOnSilence) {
  Session session(Options("realtime"));
  std::promise<std::vector<std::string>> bound;
  auto got = bound.get_future();
  ServeOptions o;
  o.bind = "tcp://127.0.0.1:*";
  o.commands_bind = "tcp://127.0.0.1:*";
  o.speed = 4.0;
  o.silence_s = 0.3;
  o.duration_s = 1.5;
  o.on_ready = [&bound](const std::vector<std::string>& e) { bound.set_value(e); };
  RealtimeStats st;
  std::thread t([&] { st = ServeRealtime(session, o, nullptr); });
  const std::vector<std::string> endpoints = got.get();
  zmq::context_t ctx;
  zmq::socket_t sub(ctx, zmq::socket_type::sub);
  sub.set(zmq::sockopt::subscribe, "event");
  sub.set(zmq::sockopt::rcvtimeo, 5000);
  sub.connect(endpoints[0]);
  zmq::socket_t push(ctx, zmq::socket_type::push);
  push.set(zmq::sockopt::linger, 1000);
  push.connect(endpoints[1]);
  // the boat fails safe; a command brings it back, and the silence after it fails safe again.
  std::vector<zmq::message_t> parts;
  std::vector<Json> events;
  for (int k = 0; k < 3; ++k) {
    if (k == 1)
      push.send(zmq::buffer(std::string(R"({"v":1,"type":"command","heading_rad":1.2})")),
                zmq::send_flags::none);
    parts.clear();
    ASSERT_TRUE(zmq::recv_multipart(sub, std::back_inserter(parts)));
    events.push_back(Json::parse(parts[1].to_string()));
  }
  push.send(zmq::buffer(std::string("not json")), zmq::send_flags::none);
  t.join();
  EXPECT_EQ(events[0]["event"], "failsafe");
  EXPECT_EQ(events[1]["event"], "resumed");
  EXPECT_EQ(events[2]["event"], "failsafe");
  // silence is wall time: 0.3 s is 1.2 s of sim at x4, less what the sim lags the wall clock
  // on a loaded machine (kLag of sim time, 25 ms of wall time).
  constexpr double kLag = 0.1;
  EXPECT_GE(events[0]["t"].get<double>(), 1.2 - kLag);
  EXPECT_LT(events[0]["t"].get<double>(), 1.2 + 0.5);
  EXPECT_GE(events[2]["t"].get<double>() - events[1]["t"].get<double>(), 1.2 - kLag);
  EXPECT_EQ(st.failsafes, 2);
  EXPECT_EQ(st.commands, 1);
  EXPECT_EQ(st.dropped, 1);
  // a frame per capture sample: 120 Hz of a 240 Hz sim.
  EXPECT_NEAR(static_cast<double>(st.frames), st.steps / 2.0, 3.0);
  // paced: the sim time is the wall time times the speed (within what a loaded machine lags).
  EXPECT_NEAR(st.sim_s, 4.0 * st.wall_s, 0.25 * 4.0 * st.wall_s);
}

}  // namespace
}  // namespace tacksim::live
