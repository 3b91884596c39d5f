// live/protocol: every request decodes to what its fields say; everything else is refused with
// the field named, before the server acts on it.

#include "live/protocol.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

namespace tacksim::live {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& message) {
  try {
    Decode(message);
  } catch (const ProtocolError& e) {
    return e.what();
  }
  return "";
}

TEST(ProtocolTest, EachRequestDecodesToItsFields) {
  Request r = Decode(
      R"({"v":1,"type":"reset","seed":7,"overrides":{"b.k":2.5,"a.k":true,"c":"x"},"control":"maze"})");
  EXPECT_EQ(r.type, Request::Type::kReset);
  EXPECT_EQ(r.seed, 7u);
  EXPECT_EQ(r.control, Control::kMaze);
  ASSERT_EQ(r.overrides.size(), 3u);  // in the message's order, not sorted
  EXPECT_EQ(r.overrides[0].key, "b.k");
  EXPECT_EQ(r.overrides[0].value, "2.5");
  EXPECT_EQ(r.overrides[1].value, "true");
  EXPECT_EQ(r.overrides[2].value, "x");

  r = Decode(R"({"v":1,"type":"reset","overrides":["start.heading_deg=45"]})");
  ASSERT_EQ(r.overrides.size(), 1u);
  EXPECT_EQ(r.overrides[0].key, "start.heading_deg");
  EXPECT_EQ(r.control, Control::kHeading);

  r = Decode(R"({"v":1,"type":"step","heading_rad":0.7853981633974483,"duration_s":0.025})");
  EXPECT_EQ(r.command.kind, BoatCommand::Kind::kHeading);
  EXPECT_EQ(r.command.heading_rad, 0.7853981633974483);  // exact: JSON's shortest text round-trips
  EXPECT_EQ(r.duration_s, 0.025);

  r = Decode(R"({"v":1,"type":"step","rudder_rad":-0.1,"sheet_rad":0.3,"duration_s":1})");
  EXPECT_EQ(r.command.kind, BoatCommand::Kind::kServos);
  EXPECT_EQ(r.command.rudder_rad, -0.1);
  EXPECT_EQ(r.command.sheet_rad, 0.3);

  r = Decode(R"({"v":1,"type":"step","move":"left"})");
  EXPECT_EQ(r.command.kind, BoatCommand::Kind::kMove);
  EXPECT_EQ(r.command.move, Action::kLeft);
  EXPECT_EQ(r.duration_s, 0.0);

  r = Decode(R"({"v":1,"type":"blower","index":3,"on":false})");
  EXPECT_EQ(r.blower.index, 3);
  EXPECT_EQ(r.blower.on, 0);
  EXPECT_LT(r.blower.speed_mps, 0.0);

  r = Decode(R"({"v":1,"type":"command","heading_rad":1})");
  EXPECT_EQ(r.type, Request::Type::kCommand);
  EXPECT_EQ(Decode(R"({"v":1,"type":"info"})").type, Request::Type::kInfo);
  EXPECT_EQ(Decode(R"({"type":"close","v":1})").type, Request::Type::kClose);
}

TEST(ProtocolTest, SeedsAreExactIntegersUpTo2To53) {
  EXPECT_EQ(Decode(R"({"v":1,"type":"reset","seed":9007199254740992})").seed, uint64_t{1} << 53);
  EXPECT_EQ(Decode(R"({"v":1,"type":"reset","seed":3.0})").seed, 3u);
  EXPECT_THAT(ErrorOf(R"({"v":1,"type":"reset","seed":9007199254740993})"),
              HasSubstr("seed: 9007199254740993 is over 2^53"));
  EXPECT_THAT(ErrorOf(R"({"v":1,"type":"reset","seed":3.5})"),
              HasSubstr("seed: must be a whole number"));
  EXPECT_THAT(ErrorOf(R"({"v":1,"type":"reset","seed":-1})"), HasSubstr("seed: -1 is outside"));
  EXPECT_THAT(ErrorOf(R"({"v":1,"type":"reset","seed":true})"),
              HasSubstr("seed: must be a number"));
  EXPECT_THAT(ErrorOf(R"({"v":1,"type":"reset","seed":1e400})"),
              HasSubstr("message: not JSON"));  // beyond a double
}

TEST(ProtocolTest, WhatCannotBeTakenIsRefusedWithTheFieldNamed) {
  const struct {
    const char* message;
    const char* error;
  } kCases[] = {
      {"", "message: not JSON"},
      {"{\"v\":1,\"type\":\"step\"", "message: not JSON"},  // truncated
      {"[1,2]", "message: must be a JSON object"},
      {R"({"type":"info"})", "v: missing"},
      {R"({"v":2,"type":"info"})", "v: 2: this server speaks version 1"},
      {R"({"v":"1","type":"info"})", "v: \"1\""},
      {R"({"v":1})", "type: missing"},
      {R"({"v":1,"type":"jump"})", "type: 'jump': expected"},
      {R"({"v":1,"type":7})", "type: must be a string"},
      {R"({"v":1,"type":"info","extra":1})", "extra: unknown field of a info message"},
      {R"({"v":1,"type":"step","heading_rad":1})", "duration_s: must be > 0"},
      {R"({"v":1,"type":"step","heading_rad":"1","duration_s":1})",
       "heading_rad: must be a number"},
      {R"({"v":1,"type":"step","heading_rad":1e308,"duration_s":1})",
       "heading_rad: 1e+308 is outside"},
      {R"({"v":1,"type":"step","heading_rad":1,"duration_s":1e9})",
       "duration_s: 1e+09 is outside [0, 600]"},
      {R"({"v":1,"type":"step","heading_rad":1,"duration_s":-1})", "duration_s: -1 is outside"},
      {R"({"v":1,"type":"step","rudder_rad":0.1,"duration_s":1})", "sheet_rad: missing"},
      {R"({"v":1,"type":"step","heading_rad":1,"rudder_rad":0,"sheet_rad":0,"duration_s":1})",
       "command: give one of"},
      {R"({"v":1,"type":"step","move":"down"})", "move: 'down': expected left, right or up"},
      {R"({"v":1,"type":"command","move":"up"})", "command: give heading_rad"},
      {R"({"v":1,"type":"command"})", "command: give heading_rad"},
      {R"({"v":1,"type":"reset","overrides":{"a":[1,2]}})",
       "overrides.a: must be a number, a boolean or a string"},
      {R"({"v":1,"type":"reset","overrides":{"a":"x\u0000y"}})",
       "overrides.a: a control character"},
      {R"({"v":1,"type":"reset","overrides":{"":1}})", "overrides: an empty key"},
      {R"({"v":1,"type":"reset","overrides":["nokey"]})", "overrides[0]:"},
      {R"({"v":1,"type":"reset","overrides":5})", "overrides: must be an object"},
      {R"({"v":1,"type":"reset","control":"joystick"})",
       "control: 'joystick': expected heading or maze"},
      {R"({"v":1,"type":"blower","on":true})", "index: missing"},
      {R"({"v":1,"type":"blower","index":1.5,"on":true})", "index: must be an integer"},
      {R"({"v":1,"type":"blower","index":-1,"on":true})", "index: outside"},
      {R"({"v":1,"type":"blower","index":0})", "blower: give on, speed_mps or both"},
      {R"({"v":1,"type":"blower","index":0,"speed_mps":0})", "speed_mps: 0 is outside"},
      {R"({"v":1,"type":"blower","index":0,"on":1})", "on: must be true or false"},
  };
  for (const auto& c : kCases) EXPECT_THAT(ErrorOf(c.message), HasSubstr(c.error)) << c.message;
}

TEST(ProtocolTest, AnOversizedMessageIsRefusedUnread) {
  std::string big = R"({"v":1,"type":"info","pad":")" + std::string(kMaxMessageBytes, 'x') + "\"}";
  EXPECT_THAT(ErrorOf(big),
              HasSubstr("message: " + std::to_string(big.size()) + " bytes; the limit is 65536"));
}

TEST(ProtocolTest, TheErrorReplyIsValidJsonWhateverTheText) {
  const std::string reply = ErrorReply(std::string("bad \xff\xfe byte \"quoted\""));
  // the bytes that are not UTF-8 replaced, so that any client's JSON parser reads it.
  const nlohmann::json j = nlohmann::json::parse(reply);
  EXPECT_EQ(j["type"], "error");
  EXPECT_EQ(j["v"], kProtocolVersion);
  EXPECT_THAT(reply, HasSubstr(R"(\"quoted\")"));
}

}  // namespace
}  // namespace tacksim::live
