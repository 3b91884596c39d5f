#pragma once
// the messages of tacksim serve (docs/live.md has the table, field by field, with units): JSON
// objects, one a ZeroMQ message, each with the protocol version "v". Decoding is strict, as the
// scene loader is: an unknown field, a wrong type, a number that is not finite or out of range,
// a string with a control character is an error that names the field.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "policy/qlearning.h"
#include "sim/scene_io.h"

namespace tacksim::live {

inline constexpr int kProtocolVersion = 1;
/// Larger messages get an error reply (lock-step) or are dropped (real time) unread.
inline constexpr size_t kMaxMessageBytes = 64 * 1024;
/// ZeroMQ closes the connection of a peer that sends more than this (ZMQ_MAXMSGSIZE): the
/// server never holds a larger message in memory.
inline constexpr int64_t kMaxTransportBytes = 1 << 20;
/// The longest step one request may ask for, s: a request is answered within a second or so.
inline constexpr double kMaxStepS = 600.0;
/// Seeds are exact integers of a double (JSON's numbers, Python's floats): [0, 2^53].
inline constexpr uint64_t kMaxSeed = uint64_t{1} << 53;
/// Overrides a reset may carry.
inline constexpr size_t kMaxOverrides = 256;

/// A message that cannot be taken: what() is "field: what is wrong".
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What steers the boat in an episode, chosen at reset: a heading set-point for the PID (and
/// servo commands when they come), or maze moves for the scene's policy executor.
enum class Control { kHeading, kMaze };
const char* ControlName(Control c);

/// A command to the boat: a heading set-point for the PID, the two servo commands themselves,
/// or (maze control) the next maze move.
struct BoatCommand {
  enum class Kind { kNone, kHeading, kServos, kMove };
  Kind kind = Kind::kNone;
  double heading_rad = 0.0;
  double rudder_rad = 0.0, sheet_rad = 0.0;
  Action move = Action::kUp;
};
const char* CommandKindName(BoatCommand::Kind k);

/// One blower switched: on or off, and its exit speed, either or both.
struct BlowerCommand {
  int index = 0;
  int on = -1;              ///< 1 on, 0 off, -1 unchanged
  double speed_mps = -1.0;  ///< the exit speed when on, m/s; < 0 unchanged
};

struct Request {
  enum class Type { kReset, kStep, kCommand, kBlower, kInfo, kClose };
  Type type = Type::kInfo;
  // reset
  uint64_t seed = 0;
  std::vector<SceneOverride> overrides;
  Control control = Control::kHeading;
  // step (lock-step) and command (real time)
  BoatCommand command;
  double duration_s = 0.0;  ///< step: sim time to run; 0 with a move: to the next decision
  // blower
  BlowerCommand blower;
};
const char* RequestTypeName(Request::Type t);

/// Decodes one message. Throws ProtocolError for anything but a well-formed request of this
/// protocol's version (oversized, not JSON, not an object, a missing or unknown field, a value of
/// the wrong type or out of range).
Request Decode(std::string_view bytes);

/// The error reply: {"v": 1, "type": "error", "error": what}.
std::string ErrorReply(const std::string& what);

}  // namespace tacksim::live
