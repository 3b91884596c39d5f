#pragma once
// tacksim serve's sockets (ZeroMQ): the lock-step server (REP: one request, one reply, the sim
// still in between) and the real-time one (the sim paced by the wall clock; capture frames,
// events and status on PUB, commands taken from PULL whenever they come). docs/live.md.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "live/session.h"

namespace tacksim::live {

struct ServeOptions {
  std::string bind = "tcp://127.0.0.1:5555";  ///< REP (lock-step) or PUB (real time)
  std::string commands_bind;                  ///< real time's PULL; empty: bind's TCP port + 1
  bool allow_remote = false;                  ///< bind an address other than loopback
  double speed = 1.0;                         ///< real time: sim seconds per wall second
  double silence_s = 1.0;   ///< real time: fail safe after this long without a command
  double duration_s = 0.0;  ///< real time: stop after this much wall time (0: when stopped)
  double status_hz = 1.0;   ///< real time: status messages a wall second
  /// Called once the sockets are bound, with their endpoints (a "*" port resolved).
  std::function<void(const std::vector<std::string>& endpoints)> on_ready;
};

/// What makes `endpoint` no address to serve on: not tcp://, ipc:// or inproc://, or (without
/// `allow_remote`) a TCP address other than loopback (127.0.0.1, localhost, [::1]); or "".
std::string EndpointProblem(const std::string& endpoint, bool allow_remote);
/// The real-time command endpoint beside `bind`: its TCP port + 1 ("*" stays "*"). InputError
/// for an endpoint without a TCP port (ipc://, inproc://: give --commands-bind).
std::string CommandsEndpoint(const std::string& bind);

/// What one lock-step request makes of the session: the reply's bytes (an error reply for a
/// message that cannot be taken), and whether it was a close. `wall_s` stamps commands.
std::string Answer(Session& s, const std::string& message, double wall_s, bool* close);

/// Serves lock-step requests until a close request, `*stop` or `o.duration_s` of wall time (at
/// the first wait for a request after it). InputError for an endpoint that
/// EndpointProblem refuses or that cannot be bound.
void ServeLockstep(Session& s, const ServeOptions& o, const std::atomic<bool>* stop);

/// Counts of a real-time run.
struct RealtimeStats {
  long steps = 0, frames = 0, commands = 0, dropped = 0, failsafes = 0;
  double sim_s = 0.0, wall_s = 0.0;  ///< the run's sim time and wall time
  /// The wall time between consecutive frames as they were published, s (within an episode).
  std::vector<double> frame_gaps_s;
};

/// Runs the session in real time until `o.duration_s` of wall time or `*stop`.
RealtimeStats ServeRealtime(Session& s, const ServeOptions& o, const std::atomic<bool>* stop);

}  // namespace tacksim::live
