#include "fuzz/harnesses.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "base/error.h"
#include "batch/runs.h"
#include "policy/maze.h"
#include "policy/qlearning.h"
#include "policy/table_file.h"
#include "sim/episode.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"
#include "sim2real/mocap_log.h"
#include "sim2real/validate.h"
#include "cli/app.h"
#include "live/server.h"

#ifndef TACKSIM_SOURCE_DIR
#error "TACKSIM_SOURCE_DIR names the source tree (the scenes the fuzzed scenes may extend)"
#endif

namespace tacksim::fuzz {
namespace {

const std::string kScenes = std::string(TACKSIM_SOURCE_DIR) + "/scenes";
const std::string kExamples = std::string(TACKSIM_SOURCE_DIR) + "/examples/data";

std::string Text(const uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

}  // namespace

void Scene(const uint8_t* data, size_t size) {
  const std::string text = Text(data, size);
  std::vector<SceneOverride> sets;
  size_t at = 0;
  while (text.compare(at, 5, "#set ") == 0) {
    const size_t end = text.find('\n', at);
    sets.push_back(ParseOverride(text.substr(at + 5, end == std::string::npos ? std::string::npos : end - at - 5)));
    if (end == std::string::npos) break;
    at = end + 1;
  }
  tacksim::Scene s = LoadSceneFromString(text, "fuzz.yaml", kScenes, sets);
  (void)SceneSha256(s);
  (void)SceneToJson(s);
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  PolicyParams p = s.policy;
  p.episodes = 3;
  (void)Train(maze, p);
  s.episode.timeout_s = 0.1;
  Episode e(s, 0, std::make_unique<HoldHeading>(s.start.heading_rad));
  e.Run();
}

void Log(const uint8_t* data, size_t size) {
  if (size == 0) return;
  static const char* const kFormats[] = {"auto", "motive", "vicon", "plain"};
  const std::string text = Text(data + 1, size - 1);
  const RealLog log = ImportLog(text, "fuzz.csv", kFormats[data[0] % 4], CaptureParams{}, CleaningOptions{});
  (void)log.report.ToJson(log.segments, CleaningOptions{});
  LogCommands commands;
  ReadCommands(text, "fuzz.csv", CaptureParams{}, 0.0, &commands);
}

void QTable(const uint8_t* data, size_t size) {
  static const Maze maze = BuildMaze(MazeSpecFromScene(LoadScene(kScenes + "/scenario3_c2f.yaml")));
  (void)PolicyFromYaml(Text(data, size), "fuzz.yaml", maze);
}

void RunsCsv(const uint8_t* data, size_t size) { (void)ParseRunsCsv(Text(data, size), "runs.csv"); }

void Manifest(const uint8_t* data, size_t size) {
  (void)LoadCampaignFromString(Text(data, size), "fuzz.yaml", kExamples, "fuzz");
}

void CommandLine(const uint8_t* data, size_t size) {
  std::vector<std::string> words = {"tacksim"};
  std::string cur;
  for (size_t i = 0; i < size && words.size() <= 64; ++i) {
    if (data[i] != 0) {
      cur += static_cast<char>(data[i]);
      continue;
    }
    words.push_back(cur);
    cur.clear();
  }
  if (words.size() <= 64) words.push_back(cur);
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());
  const std::unique_ptr<tacksim::CommandLine> cl = MakeCommandLine();
  std::ostringstream out, err;
  const int status = ParseCommandLine(*cl, static_cast<int>(argv.size()), argv.data(), out, err);
  // a refusal is one line naming what is wrong; help and version print and succeed.
  if (status == 2) {
    const std::string e = err.str();
    if (e.empty() || e.back() != '\n' || std::count(e.begin(), e.end(), '\n') != 1)
      throw std::logic_error("a parse error of not one line: " + e.substr(0, 200));
    throw InputError(e);
  }
  if (status > 0) throw std::logic_error("parse status " + std::to_string(status));
}

void LiveMessage(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  live::Request r;
  try {
    r = live::Decode(bytes);
  } catch (const live::ProtocolError& e) {
    throw InputError(e.what());
  }
  if (r.type == live::Request::Type::kStep && r.duration_s > 1.0) return;
  static live::Session* session = [] {
    live::SessionOptions o;
    o.load = [](const std::vector<SceneOverride>& overrides) {
      return LoadScene(std::string(TACKSIM_SOURCE_DIR) + "/scenes/testbed.yaml", overrides);
    };
    o.mode = "lockstep";
    return new live::Session(o);  // for the whole run (a fuzzer never returns from main)
  }();
  bool close = false;
  const std::string reply = live::Answer(*session, bytes, 0.0, &close);
  const nlohmann::json j = nlohmann::json::parse(reply);  // throws (and aborts the fuzzer) if not JSON
  if (!j.is_object() || !j.contains("type")) throw std::logic_error("a reply without a type: " + reply);
  if (j["type"] == "error") throw InputError(j["error"].get<std::string>());
}

void Guard(void (*f)(const uint8_t*, size_t), const uint8_t* data, size_t size) {
  try {
    f(data, size);
  } catch (const InputError&) {
    // bad input, refused as it should be
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not an InputError: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "not an InputError: an unknown exception\n");
    std::abort();
  }
}

}  // namespace tacksim::fuzz
