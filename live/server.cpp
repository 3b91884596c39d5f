#include "live/server.h"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <thread>
#include <zmq.hpp>

#include "base/error.h"
#include "base/format.h"

namespace tacksim::live {
namespace {

using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

std::string Dump(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// a socket bound to `endpoint` after the loopback check; InputError names the flag and reason.
zmq::socket_t Bind(zmq::context_t& ctx, zmq::socket_type type, const std::string& endpoint,
                   bool allow_remote, const std::string& flag) {
  const std::string problem = EndpointProblem(endpoint, allow_remote);
  if (!problem.empty()) throw InputError(flag + " " + endpoint + ": " + problem);
  zmq::socket_t s(ctx, type);
  s.set(zmq::sockopt::maxmsgsize, kMaxTransportBytes);
  s.set(zmq::sockopt::linger, 0);
  try {
    s.bind(endpoint);
  } catch (const zmq::error_t& e) {
    throw InputError(flag + " " + endpoint + ": cannot bind (" + e.what() + ")");
  }
  return s;
}

// one whole message (all its parts); false when none is waiting (non-blocking) or interrupted.
bool Receive(zmq::socket_t& s, std::vector<zmq::message_t>* parts, zmq::recv_flags flags) {
  parts->clear();
  for (;;) {
    zmq::message_t m;
    zmq::recv_result_t got;
    try {
      got = s.recv(m, parts->empty() ? flags : zmq::recv_flags::none);
    } catch (const zmq::error_t& e) {
      if (e.num() == EINTR && parts->empty()) return false;
      throw;
    }
    if (!got) return false;
    const bool more = m.more();
    parts->push_back(std::move(m));
    if (!more) return true;
  }
}

// waits up to `timeout` for `s` to have a message; false on a timeout or a signal.
bool Wait(zmq::socket_t& s, std::chrono::milliseconds timeout) {
  zmq::pollitem_t item{s.handle(), 0, ZMQ_POLLIN, 0};
  try {
    return zmq::poll(&item, 1, timeout) > 0;
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return false;
    throw;
  }
}

void Publish(zmq::socket_t& pub, const char* topic, const Json& j) {
  pub.send(zmq::buffer(std::string_view(topic)),
           zmq::send_flags::sndmore | zmq::send_flags::dontwait);
  pub.send(zmq::buffer(Dump(j)), zmq::send_flags::dontwait);
}

bool Stopped(const std::atomic<bool>* stop) { return stop && stop->load(); }

}  // namespace

std::string EndpointProblem(const std::string& endpoint, bool allow_remote) {
  if (endpoint.rfind("ipc://", 0) == 0 || endpoint.rfind("inproc://", 0) == 0)
    return endpoint.size() > 9 ? "" : "no path";
  if (endpoint.rfind("tcp://", 0) != 0)
    return "expected tcp://HOST:PORT, ipc://PATH or inproc://NAME";
  const std::string rest = endpoint.substr(6);
  const size_t colon = rest.rfind(':');
  if (colon == std::string::npos || colon + 1 == rest.size())
    return "no port (tcp://127.0.0.1:5555)";
  const std::string host = rest.substr(0, colon), port = rest.substr(colon + 1);
  if (port != "*" && (port.find_first_not_of("0123456789") != std::string::npos ||
                      port.size() > 5 || std::stoi(port) < 1 || std::stoi(port) > 65535))
    return "port '" + port + "': expected 1-65535 or *";
  if (allow_remote) return "";
  if (host == "127.0.0.1" || host == "localhost" || host == "[::1]") return "";
  return "not a loopback address: a controller on another machine could drive the boat "
         "(--allow-remote to serve it)";
}

std::string CommandsEndpoint(const std::string& bind) {
  const size_t colon = bind.rfind(':');
  if (bind.rfind("tcp://", 0) != 0 || colon == std::string::npos || colon < 6)
    throw InputError("--bind " + bind +
                     ": no TCP port to put the commands beside: give --commands-bind");
  const std::string port = bind.substr(colon + 1);
  if (port == "*") return bind;
  if (port.empty() || port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5)
    throw InputError("--bind " + bind + ": port '" + port + "' is not a number");
  const int p = std::stoi(port);
  if (p >= 65535)
    throw InputError("--bind " + bind +
                     ": no port above it for the commands: give --commands-bind");
  return bind.substr(0, colon + 1) + std::to_string(p + 1);
}

std::string Answer(Session& s, const std::string& message, double wall_s, bool* close) {
  *close = false;
  try {
    const Request r = Decode(message);
    switch (r.type) {
      case Request::Type::kReset: {
        s.Reset(r);
        Json j = s.State();
        j["type"] = "reset";
        return Dump(j);
      }
      case Request::Type::kStep: {
        const Episode& e = s.episode();
        if (e.done())
          throw ProtocolError(std::string("step: the episode ended (") + OutcomeName(e.outcome()) +
                              " at t=" + FormatDouble(e.time_s()) + " s): reset first");
        // the command and the steps are checked before either is taken: a bad step changes nothing.
        s.CheckCommand(r.command);
        const long steps = r.duration_s > 0.0 ? s.StepsOf(r.duration_s) : 0;
        s.Command(r.command, wall_s);
        if (steps > 0)
          s.Step(steps);
        else
          s.StepToDecision();
        Json j = s.State();
        j["type"] = "step";
        return Dump(j);
      }
      case Request::Type::kBlower: {
        s.Blower(r.blower, wall_s);
        return Dump(Json{{"v", kProtocolVersion}, {"type", "blower"}, {"blowers", s.Blowers()}});
      }
      case Request::Type::kInfo:
        return Dump(s.Info());
      case Request::Type::kClose:
        *close = true;
        return Dump(Json{{"v", kProtocolVersion}, {"type", "close"}});
      case Request::Type::kCommand:
        throw ProtocolError("type: 'command' is a real-time message; lock-step takes step");
    }
  } catch (const ProtocolError& e) {
    return ErrorReply(e.what());
  } catch (const InputError& e) {
    return ErrorReply(e.what());
  }
  return ErrorReply("message: not answered");
}

void ServeLockstep(Session& s, const ServeOptions& o, const std::atomic<bool>* stop) {
  zmq::context_t ctx(1);
  zmq::socket_t rep = Bind(ctx, zmq::socket_type::rep, o.bind, o.allow_remote, "--bind");
  if (o.on_ready) o.on_ready({rep.get(zmq::sockopt::last_endpoint)});
  const Clock::time_point t0 = Clock::now();
  std::vector<zmq::message_t> parts;
  while (!Stopped(stop) && !(o.duration_s > 0.0 && Seconds(Clock::now() - t0) >= o.duration_s)) {
    if (!Wait(rep, std::chrono::milliseconds(100)) ||
        !Receive(rep, &parts, zmq::recv_flags::dontwait))
      continue;
    bool close = false;
    std::string reply;
    if (parts.size() != 1) {
      reply = ErrorReply("message: " + std::to_string(parts.size()) +
                         " parts; a request is one JSON object");
    } else {
      reply = Answer(s, parts[0].to_string(), Seconds(Clock::now() - t0), &close);
    }
    // a client gone since it asked: REP drops the reply, and the next request is served.
    rep.send(zmq::buffer(reply), zmq::send_flags::none);
    if (close) break;
  }
  s.Finish();
}

RealtimeStats ServeRealtime(Session& s, const ServeOptions& o, const std::atomic<bool>* stop) {
  if (!(o.speed > 0.0 && o.speed <= 100.0))
    throw InputError("--speed " + FormatDouble(o.speed) + ": must be in (0, 100]");
  if (!(o.silence_s > 0.0 && o.silence_s <= 3600.0))
    throw InputError("--silence-s " + FormatDouble(o.silence_s) + ": must be in (0, 3600]");
  const std::string commands = o.commands_bind.empty() ? CommandsEndpoint(o.bind) : o.commands_bind;
  zmq::context_t ctx(1);
  zmq::socket_t pub = Bind(ctx, zmq::socket_type::pub, o.bind, o.allow_remote, "--bind");
  zmq::socket_t pull =
      Bind(ctx, zmq::socket_type::pull, commands, o.allow_remote, "--commands-bind");
  if (o.on_ready)
    o.on_ready({pub.get(zmq::sockopt::last_endpoint), pull.get(zmq::sockopt::last_endpoint)});

  RealtimeStats st;
  const Clock::time_point t0 = Clock::now();
  const auto wall = [&] { return Seconds(Clock::now() - t0); };
  // the wall time at which the episode's sim time t is due: origin + t / speed.
  Clock::time_point origin = t0;
  double last_command_s = 0.0;  // silence counts from the start: a boat nobody drives fails safe
  std::string last_error;
  const double status_every_s = o.status_hz > 0.0 ? 1.0 / o.status_hz : kInf;
  double next_status_s = 0.0;
  std::vector<zmq::message_t> parts;
  Clock::time_point last_frame = t0;
  int last_frame_episode = -1;

  const auto status = [&] {
    const Episode& e = s.episode();
    Json j{{"v", kProtocolVersion},
           {"type", "status"},
           {"wall_s", wall()},
           {"t", e.time_s()},
           {"episode", s.episode_index()},
           {"lag_s", Seconds(Clock::now() - origin) - e.time_s() / o.speed},
           {"commands", st.commands},
           {"dropped", st.dropped},
           {"last_error", last_error},
           {"failsafe", s.failing_safe()},
           {"blowers", s.Blowers()},
           {"done", e.done()},
           {"outcome", OutcomeName(e.outcome())}};
    Publish(pub, "status", j);
  };
  // every waiting command, taken now; what cannot be taken is counted and dropped.
  const auto take_commands = [&] {
    while (Receive(pull, &parts, zmq::recv_flags::dontwait)) {
      try {
        if (parts.size() != 1)
          throw ProtocolError("message: " + std::to_string(parts.size()) + " parts");
        const Request r = Decode(parts[0].to_string_view());
        switch (r.type) {
          case Request::Type::kCommand:
            s.Command(r.command, wall());
            last_command_s = wall();  // the boat's link hears from the controller
            break;
          case Request::Type::kBlower:
            s.Blower(r.blower, wall());
            break;
          case Request::Type::kReset:
            s.Reset(r);
            origin = Clock::now();
            last_command_s = wall();
            break;
          default:
            throw ProtocolError(
                std::string("type: '") + RequestTypeName(r.type) +
                "' is a lock-step request; real time takes command, blower and reset");
        }
        ++st.commands;
      } catch (const ProtocolError& e) {
        ++st.dropped, last_error = e.what();
      } catch (const InputError& e) {
        ++st.dropped, last_error = e.what();
      }
    }
  };
  const auto publish_events = [&] {
    for (const Json& e : s.TakeEvents()) {
      Json j{{"v", kProtocolVersion}, {"type", "event"}, {"episode", s.episode_index()}};
      j.update(e);
      Publish(pub, "event", j);
    }
  };

  while (!Stopped(stop) && !(o.duration_s > 0.0 && wall() >= o.duration_s)) {
    const Episode& e = s.episode();
    if (wall() >= next_status_s) {
      status();
      next_status_s += status_every_s;
    }
    if (e.done()) {  // waits for a reset, still listening and reporting
      if (Wait(pull, std::chrono::milliseconds(20))) take_commands();
      publish_events();
      continue;
    }
    // wait for the wall clock to reach the end of the next step, taking commands meanwhile:
    // poll to the last millisecond, then sleep to the due time.
    const Clock::time_point due =
        origin + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                     (e.time_s() + 1.0 / e.scene().physics.rate_hz) / o.speed));
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(due - Clock::now());
      if (left.count() < 1) break;
      if (Wait(pull, left - std::chrono::milliseconds(1))) take_commands();
      if (Stopped(stop)) break;
    }
    std::this_thread::sleep_until(due);
    take_commands();
    if (wall() - last_command_s > o.silence_s && !s.failing_safe() && !s.episode().done()) {
      s.FailSafeNow(wall());
      ++st.failsafes;
    }
    s.Step(1);
    ++st.steps;
    st.sim_s += 1.0 / s.episode().scene().physics.rate_hz;
    if (s.TakeNewFrame()) {
      Publish(pub, "frame", s.Frame());
      const Clock::time_point now = Clock::now();
      if (st.frames > 0 && s.episode_index() == last_frame_episode) st.frame_gaps_s.push_back(Seconds(now - last_frame));
      last_frame = now, last_frame_episode = s.episode_index();
      ++st.frames;
    }
    publish_events();
  }
  st.wall_s = wall();
  status();
  s.Finish();
  return st;
}

}  // namespace tacksim::live
