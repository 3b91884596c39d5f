#include "live/protocol.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "base/format.h"

namespace tacksim::live {
namespace {

using Json = nlohmann::ordered_json;

[[noreturn]] void Bad(const std::string& field, const std::string& what) {
  throw ProtocolError(field + ": " + what);
}

// a string without control characters (a NUL would cut a key short further in).
std::string Text(const Json& j, const std::string& field) {
  if (!j.is_string()) Bad(field, "must be a string");
  const std::string& s = j.get_ref<const std::string&>();
  for (const char c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      Bad(field, "a control character in the string");
  return s;
}

double Number(const Json& j, const std::string& field, double low, double high) {
  if (!j.is_number()) Bad(field, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) Bad(field, "must be finite");
  if (v < low || v > high)
    Bad(field,
        FormatDouble(v) + " is outside [" + FormatDouble(low) + ", " + FormatDouble(high) + "]");
  return v;
}

uint64_t Seed(const Json& j) {
  // an exact integer: 3 or 3.0 (what a float of Python's sends), never 3.5 or true.
  if (j.is_number_unsigned()) {
    const uint64_t s = j.get<uint64_t>();
    if (s > kMaxSeed) Bad("seed", std::to_string(s) + " is over 2^53");
    return s;
  }
  const double v = Number(j, "seed", 0.0, static_cast<double>(kMaxSeed));
  if (v != std::floor(v)) Bad("seed", "must be a whole number");
  return static_cast<uint64_t>(v);
}

// the override's value as a --set value: numbers in shortest round-trip text, booleans as YAML's.
std::string OverrideValue(const Json& v, const std::string& field) {
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_unsigned()) return std::to_string(v.get<uint64_t>());
  if (v.is_number_integer()) return std::to_string(v.get<int64_t>());
  if (v.is_number()) return FormatDouble(Number(v, field, -kInf, kInf));
  if (v.is_string()) return Text(v, field);
  Bad(field, "must be a number, a boolean or a string (a vector's elements as key[i])");
}

std::vector<SceneOverride> Overrides(const Json& j) {
  std::vector<SceneOverride> out;
  if (j.is_object()) {
    if (j.size() > kMaxOverrides) Bad("overrides", "more than " + std::to_string(kMaxOverrides));
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string field = "overrides." + it.key();
      const std::string key = Text(Json(it.key()), field);
      if (key.empty()) Bad("overrides", "an empty key");
      out.push_back({key, OverrideValue(it.value(), field)});
    }
    return out;
  }
  if (j.is_array()) {  // "key=value" texts, as --set takes them
    if (j.size() > kMaxOverrides) Bad("overrides", "more than " + std::to_string(kMaxOverrides));
    for (size_t i = 0; i < j.size(); ++i) {
      const std::string field = "overrides[" + std::to_string(i) + "]";
      try {
        out.push_back(ParseOverride(Text(j[i], field)));
      } catch (const InputError& e) {
        Bad(field, e.what());
      }
    }
    return out;
  }
  Bad("overrides", "must be an object {key: value} or a list of \"key=value\"");
}

Action Move(const Json& j) {
  const std::string m = Text(j, "move");
  if (m == "left") return Action::kLeft;
  if (m == "right") return Action::kRight;
  if (m == "up") return Action::kUp;
  Bad("move", "'" + m + "': expected left, right or up");
}

// the boat command of a step or a command message; `fields` collects the fields it took.
BoatCommand CommandOf(const Json& o, std::set<std::string>* fields) {
  BoatCommand c;
  const bool heading = o.contains("heading_rad"), rudder = o.contains("rudder_rad"),
             sheet = o.contains("sheet_rad"), move = o.contains("move");
  if (heading + (rudder || sheet) + move > 1)
    Bad("command", "give one of heading_rad, rudder_rad and sheet_rad, or move");
  if (rudder != sheet)
    Bad(rudder ? "sheet_rad" : "rudder_rad", "missing: servo commands come in pairs");
  // a command angle beyond ±2π is a units mistake (degrees sent as radians), not a heading.
  constexpr double kMaxAngle = 2.0 * kPi;
  if (heading) {
    c.kind = BoatCommand::Kind::kHeading;
    c.heading_rad = Number(o["heading_rad"], "heading_rad", -kMaxAngle, kMaxAngle);
    fields->insert("heading_rad");
  } else if (rudder) {
    c.kind = BoatCommand::Kind::kServos;
    c.rudder_rad = Number(o["rudder_rad"], "rudder_rad", -kMaxAngle, kMaxAngle);
    c.sheet_rad = Number(o["sheet_rad"], "sheet_rad", -kMaxAngle, kMaxAngle);
    fields->insert({"rudder_rad", "sheet_rad"});
  } else if (move) {
    c.kind = BoatCommand::Kind::kMove;
    c.move = Move(o["move"]);
    fields->insert("move");
  }
  return c;
}

Request::Type TypeOf(const std::string& t) {
  for (const Request::Type k :
       {Request::Type::kReset, Request::Type::kStep, Request::Type::kCommand,
        Request::Type::kBlower, Request::Type::kInfo, Request::Type::kClose})
    if (t == RequestTypeName(k)) return k;
  Bad("type", "'" + t + "': expected reset, step, command, blower, info or close");
}

}  // namespace

const char* ControlName(Control c) { return c == Control::kMaze ? "maze" : "heading"; }

const char* CommandKindName(BoatCommand::Kind k) {
  switch (k) {
    case BoatCommand::Kind::kHeading:
      return "heading";
    case BoatCommand::Kind::kServos:
      return "servos";
    case BoatCommand::Kind::kMove:
      return "move";
    default:
      return "none";
  }
}

const char* RequestTypeName(Request::Type t) {
  switch (t) {
    case Request::Type::kReset:
      return "reset";
    case Request::Type::kStep:
      return "step";
    case Request::Type::kCommand:
      return "command";
    case Request::Type::kBlower:
      return "blower";
    case Request::Type::kInfo:
      return "info";
    default:
      return "close";
  }
}

Request Decode(std::string_view bytes) {
  if (bytes.size() > kMaxMessageBytes)
    Bad("message",
        std::to_string(bytes.size()) + " bytes; the limit is " + std::to_string(kMaxMessageBytes));
  const Json o = Json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (o.is_discarded()) Bad("message", "not JSON");
  if (!o.is_object()) Bad("message", "must be a JSON object");
  if (!o.contains("v"))
    Bad("v", "missing: the protocol version (" + std::to_string(kProtocolVersion) + ")");
  if (!o["v"].is_number_integer() || o["v"].get<int64_t>() != kProtocolVersion)
    Bad("v", o["v"].dump() + ": this server speaks version " + std::to_string(kProtocolVersion));
  if (!o.contains("type")) Bad("type", "missing");
  Request r;
  r.type = TypeOf(Text(o["type"], "type"));
  std::set<std::string> taken{"v", "type"};
  switch (r.type) {
    case Request::Type::kReset:
      if (o.contains("seed")) r.seed = Seed(o["seed"]);
      if (o.contains("overrides")) r.overrides = Overrides(o["overrides"]);
      if (o.contains("control")) {
        const std::string c = Text(o["control"], "control");
        if (c == "maze")
          r.control = Control::kMaze;
        else if (c != "heading")
          Bad("control", "'" + c + "': expected heading or maze");
      }
      taken.insert({"seed", "overrides", "control"});
      break;
    case Request::Type::kStep:
    case Request::Type::kCommand:
      r.command = CommandOf(o, &taken);
      if (r.type == Request::Type::kStep) {
        if (o.contains("duration_s"))
          r.duration_s = Number(o["duration_s"], "duration_s", 0.0, kMaxStepS);
        taken.insert("duration_s");
        if (r.duration_s == 0.0 && r.command.kind != BoatCommand::Kind::kMove)
          Bad("duration_s",
              "must be > 0 (only a maze move may leave it out: to the next decision)");
      } else if (r.command.kind == BoatCommand::Kind::kNone ||
                 r.command.kind == BoatCommand::Kind::kMove) {
        Bad("command", "give heading_rad, or rudder_rad and sheet_rad");
      }
      break;
    case Request::Type::kBlower:
      if (!o.contains("index")) Bad("index", "missing: which blower (from 0)");
      if (!o["index"].is_number_integer()) Bad("index", "must be an integer");
      if (o["index"].get<int64_t>() < 0 || o["index"].get<int64_t>() > 1000)
        Bad("index", "outside [0, 1000]");
      r.blower.index = static_cast<int>(o["index"].get<int64_t>());
      if (o.contains("on")) {
        if (!o["on"].is_boolean()) Bad("on", "must be true or false");
        r.blower.on = o["on"].get<bool>() ? 1 : 0;
      }
      // as the scene's wind.blowers[i].speed_mps may be.
      if (o.contains("speed_mps"))
        r.blower.speed_mps = Number(o["speed_mps"], "speed_mps", 1e-9, 30.0);
      if (r.blower.on < 0 && r.blower.speed_mps < 0.0) Bad("blower", "give on, speed_mps or both");
      taken.insert({"index", "on", "speed_mps"});
      break;
    default:
      break;
  }
  for (auto it = o.begin(); it != o.end(); ++it)
    if (!taken.count(it.key()))
      Bad(it.key(), std::string("unknown field of a ") + RequestTypeName(r.type) + " message");
  return r;
}

std::string ErrorReply(const std::string& what) {
  return Json{{"v", kProtocolVersion}, {"type", "error"}, {"error", what}}.dump(
      -1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace tacksim::live
