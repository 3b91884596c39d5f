#include "sim/scene_io.h"
#include "sim/scene_overrides.h"
#include "sim/yaml_reader.h"

#include "base/files.h"
#include "base/format.h"
#include "base/suggest.h"

#include <openssl/evp.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace tacksim {
namespace {

namespace fs = std::filesystem;

// the line of the first byte that is not UTF-8 text (or a control character other than tab and
// line ends), or 0 when there is none: YAML is text, and names go into JSON.
int FirstLineNotText(const std::string& text) {
  int line = 1;
  size_t i = 0;
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  while (i < text.size()) {
    const unsigned char c = byte(i);
    if (c == '\n') ++line;
    size_t n = 0;  // continuation bytes
    unsigned char lo = 0x80, hi = 0xBF;  // the second byte's range (no overlong forms, no surrogates)
    if (c < 0x80) {
      if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') return line;
    } else if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return line;
    }
    if (n > 0 && i + n >= text.size()) return line;  // cut short
    for (size_t k = 1; k <= n; ++k) {
      const unsigned char b = byte(i + k);
      if (k == 1 ? (b < lo || b > hi) : (b & 0xC0) != 0x80) return line;
    }
    i += n + 1;
  }
  return 0;
}

// the line where a second YAML document starts, or 0. Found from the document markers (a line
// that starts with "---" or "..." and then a space or its end: no scalar may hold one), because
// yaml-cpp 0.7's LoadAll loops for ever on some malformed input (a lone ",": yaml-cpp pull
// request #1319, found by the scene fuzzer).
int SecondDocumentLine(const std::string& text) {
  bool content = false, ended = false;
  int line = 0;
  for (size_t at = 0; at < text.size(); ++line) {
    size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    std::string l = text.substr(at, end - at);
    at = end + 1;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    const auto marker = [&](const char* m) {
      return l.compare(0, 3, m) == 0 && (l.size() == 3 || l[3] == ' ' || l[3] == '\t');
    };
    const size_t first = l.find_first_not_of(" \t");
    const bool blank = first == std::string::npos || l[first] == '#' || (first == 0 && l[0] == '%' && !content);
    if (marker("---")) {
      if (content || ended) return line + 1;
      const size_t rest = l.find_first_not_of(" \t", 3);  // "--- {a: 1}" starts with content
      content = rest != std::string::npos && l[rest] != '#';
    } else if (marker("...")) {
      ended = true;
    } else if (!blank) {
      if (ended) return line + 1;
      content = true;
    }
  }
  return 0;
}

std::vector<fs::path>& SearchPath() {
  static std::vector<fs::path> dirs;
  return dirs;
}

fs::path Canonical(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? p.lexically_normal() : c;
}

// the roots a scene loaded from `dir` may reach: its folder tree and the search path.
std::vector<fs::path> RootsFor(const std::string& dir) {
  std::vector<fs::path> roots = {Canonical(dir.empty() ? "." : dir)};
  for (const fs::path& d : SearchPath()) roots.push_back(d);
  return roots;
}

}  // namespace

namespace yaml {

YAML::Node ParseYaml(const std::string& text, const std::string& file) {
  if (const int line = FirstLineNotText(text))
    Fail(tacksim::Where(file, line, 1), "", "not UTF-8 text (a YAML file is text)");
  if (const int line = SecondDocumentLine(text)) Fail(tacksim::Where(file, line, 1), "", "a second YAML document: a file holds one");
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    Fail(Where(file, e.mark), "", "syntax error: " + e.msg);
  }
}

std::string Shown(const std::string& key) {
  const bool plain = !key.empty() && key.size() <= 64 &&
                     key.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-[]") ==
                         std::string::npos;
  return plain ? key : "(a key that is no tacksim name)";
}

std::string ResolveReference(const std::string& dir, const std::string& name, const LoadContext& ctx,
                             const std::string& where, const std::string& key) {
  const std::string path = (fs::path(dir) / name).lexically_normal().string();
  const fs::path real = Canonical(path);
  for (const fs::path& root : ctx.roots) {
    const auto [r, p] = std::mismatch(root.begin(), root.end(), real.begin(), real.end());
    if (r == root.end()) return path;
  }
  ThrowInputError(where, key, "'" + name + "' lies outside the scene's folder (" + ctx.roots[0].string() +
                                  "); --search-path DIR allows another");
}

size_t IndexOf(const std::string& key) {
  const std::string digits = key.substr(1, key.size() - 2);
  return digits.size() > 6 ? kMaxListLength : std::stoul(digits);
}

}  // namespace yaml

namespace {

using namespace yaml;

// a scene file: `extends:` is loaded first (relative to the file), then this file's keys.
void ApplySceneText(const std::string& text, const std::string& file, const std::string& dir,
                    LoadContext* ctx, Scene* scene) {
  YAML::Node root = ParseYaml(text, file);
  if (!root.IsMap()) Fail(Where(file, root.Mark()), "", "a scene must be a mapping");
  YAML::Node body(YAML::NodeType::Map);
  for (const auto& kv : root) {
    if (!kv.first.IsScalar() || kv.first.Scalar() != "extends") continue;
    if (!kv.second.IsScalar()) Fail(Where(file, kv.second.Mark()), "extends", "must be a path");
    const std::string base = ResolveReference(dir, kv.second.Scalar(), *ctx, Where(file, kv.second.Mark()), "extends");
    for (const std::string& f : ctx->stack) {
      if (f == base) Fail(Where(file, kv.second.Mark()), "extends", "cycle through '" + base + "'");
    }
    const std::string base_text = ReadTextFile(base, Where(file, kv.second.Mark()) + ": extends", kMaxSceneFileBytes);
    ctx->stack.push_back(base);
    ApplySceneText(base_text, base, fs::path(base).parent_path().string(), ctx, scene);
    ctx->stack.pop_back();
  }
  WithReservedKey<Scene> wrapper{"extends", scene};
  YamlReader(root, file, dir, "", ctx, false).Read(wrapper);
}

Scene Finish(Scene scene, LoadContext* ctx, const std::string& file,
             const std::vector<SceneOverride>& overrides) {
  for (const SceneOverride& given : overrides) {
    const std::string where = "--set " + given.key + "=" + given.value;
    std::vector<SceneOverride> each;
    ExpandStars(given, scene, where, &each);
    for (const SceneOverride& o : each) YamlReader(OverrideNode(o, where), where, ".", "", ctx, true).Read(scene);
  }
  if (scene.physics.preset == "fast") {
    // the preset is the rate the statistics were measured at (docs/physics.md): it replaces the
    // rate a scene file inherits, and a --set of another rate beside it is a contradiction.
    const auto it = ctx->where_set.find("physics.rate_hz");
    if (it != ctx->where_set.end() && it->second.rfind("--set", 0) == 0 && scene.physics.rate_hz != kFastPresetRateHz)
      Fail(it->second, "physics.rate_hz",
           "physics.preset fast runs at " + FormatDouble(kFastPresetRateHz) +
               " Hz; set physics.preset=default to choose another rate");
    scene.physics.rate_hz = kFastPresetRateHz;
  }
  const auto [key, what] = scene.Validate();
  if (!key.empty()) {
    const auto it = ctx->where_set.find(key);
    Fail(it != ctx->where_set.end() ? it->second : file, key, what);
  }
  return scene;
}

}  // namespace

SceneOverride ParseOverride(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + text + ": expected KEY=VALUE");
  return SceneOverride{text.substr(0, eq), text.substr(eq + 1)};
}

void SetSceneSearchPath(const std::vector<std::string>& dirs) {
  SearchPath().clear();
  for (const std::string& d : dirs) AddSceneSearchPath(d);
}

void AddSceneSearchPath(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("--search-path " + dir + ": not a directory");
  SearchPath().push_back(Canonical(dir));
}

// the files' scene before overrides, and where each key was set (for the errors of Finish).
struct SceneSource::Parsed {
  std::string path;
  Scene scene;
  LoadContext ctx;
};

SceneSource::SceneSource(const std::string& path) {
  auto p = std::make_shared<Parsed>();
  p->path = path;
  const std::string text = ReadTextFile(path, "", kMaxSceneFileBytes);
  p->ctx.roots = RootsFor(fs::path(path).parent_path().string());
  p->ctx.stack.push_back(fs::path(path).lexically_normal().string());
  ApplySceneText(text, path, fs::path(path).parent_path().string(), &p->ctx, &p->scene);
  parsed_ = std::move(p);
}

Scene SceneSource::With(const std::vector<SceneOverride>& overrides) const {
  LoadContext ctx = parsed_->ctx;  // Finish records where the overrides set their keys
  return Finish(parsed_->scene, &ctx, parsed_->path, overrides);
}

const std::string& SceneSource::path() const { return parsed_->path; }

Scene LoadScene(const std::string& path, const std::vector<SceneOverride>& overrides) {
  return SceneSource(path).With(overrides);
}

Scene LoadSceneFromString(const std::string& yaml, const std::string& name,
                          const std::string& base_dir,
                          const std::vector<SceneOverride>& overrides) {
  LoadContext ctx;
  ctx.roots = RootsFor(base_dir);
  Scene scene;
  ApplySceneText(yaml, name, base_dir, &ctx, &scene);
  return Finish(std::move(scene), &ctx, name, overrides);
}

CaptureParams LoadCaptureFile(const std::string& path) {
  YAML::Node root = ParseYaml(ReadTextFile(path, "", kMaxSceneFileBytes), path);
  if (!root.IsMap()) Fail(Where(path, root.Mark()), "", "expected a mapping (up, pool_x, pool_y, forward, body, scale, rotation_deg, offset_m)");
  LoadContext ctx;
  CaptureParams c;
  YamlReader(root, path, fs::path(path).parent_path().string(), "", &ctx, false).Read(c);
  const auto [key, what] = c.Validate();
  if (!key.empty()) {
    const auto it = ctx.where_set.find(key);
    Fail(it != ctx.where_set.end() ? it->second : path, key, what);
  }
  return c;
}

namespace {

// writes every field of a struct into ordered JSON, in Serialize order.
class JsonWriter {
 public:
  explicit JsonWriter(nlohmann::ordered_json* out) : out_(out) {}
  void Scalar(const char* name, double& v, const Range&) { (*out_)[name] = v; }
  void Angle(const char* name, double& v_rad, const Range&) { (*out_)[name] = v_rad * kRadToDeg; }
  void Integer(const char* name, int& v, const Range&) { (*out_)[name] = v; }
  void Bool(const char* name, bool& v, const char* = nullptr) { (*out_)[name] = v; }
  void String(const char* name, std::string& v) { (*out_)[name] = v; }
  void Path(const char* name, std::string& v) { (*out_)[name] = v; }
  void Choice(const char* name, std::string& v, std::initializer_list<const char*>, const char* = nullptr) {
    (*out_)[name] = v;
  }
  template <class E>
  void Enum(const char* name, E& v, std::initializer_list<std::pair<E, const char*>> options) {
    for (const auto& [value, text] : options)
      if (value == v) (*out_)[name] = text;
  }
  template <int N>
  void Vector(const char* name, Eigen::Matrix<double, N, 1>& v, const Range&) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (int i = 0; i < N; ++i) a.push_back(v[i]);
    (*out_)[name] = a;
  }
  void Numbers(const char* name, std::vector<double>& v, const Range&) { (*out_)[name] = v; }
  template <class T>
  void Struct(const char* name, T& obj) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    JsonWriter w(&j);
    obj.Serialize(w);
    (*out_)[name] = j;
  }
  template <class T>
  void List(const char* name, std::vector<T>& list) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (T& e : list) {
      nlohmann::ordered_json j = nlohmann::ordered_json::object();
      JsonWriter w(&j);
      e.Serialize(w);
      a.push_back(j);
    }
    (*out_)[name] = a;
  }
  void BoatFile(const char* name, BoatParams& b) { Struct(name, b); }

 private:
  nlohmann::ordered_json* out_;
};

// the unit a key's name ends in (the house names keys by their unit: speed_mps, latency_s, …).
std::string UnitOf(const std::string& name) {
  static const std::pair<const char*, const char*> kUnits[] = {
      {"_mps2", "m/s²"}, {"_mps", "m/s"}, {"_deg_s", "°/s"}, {"_dps", "°/s"}, {"_deg", "°"}, {"_hz", "Hz"},
      {"_kgm3", "kg/m³"}, {"_m2ps", "m²/s"}, {"_nspm", "N·s/m"}, {"_nms", "N·m·s"}, {"_kg", "kg"},
      {"_m2", "m²"}, {"_m3", "m³"}, {"_m", "m"}, {"_s", "s"}, {"_frac", "fraction"}};
  for (const auto& [suffix, unit] : kUnits) {
    const std::string s = suffix;
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0) return unit;
  }
  return "";
}

std::string RangeText(const Range& r) {
  const std::string d = r.Describe();
  return d.rfind("must be ", 0) == 0 ? d.substr(8) : d;
}

// walks a struct's Serialize list and writes down each key.
class KeyLister {
 public:
  KeyLister(std::vector<SceneKey>* out, std::string path) : out_(out), path_(std::move(path)) {}
  void Scalar(const char* name, double& v, const Range& r) {
    Add(name, "number", UnitOf(name), FormatDouble(v), RangeText(r), true, r.why);
  }
  void Angle(const char* name, double& v_rad, const Range& r_deg) {
    // degrees as written (the radians' round trip leaves 6.000000000000001).
    const std::string unit = UnitOf(name) == "°/s" ? "°/s" : "°";
    Add(name, "angle", unit, FormatDouble(std::round(v_rad * kRadToDeg * 1e9) / 1e9), RangeText(r_deg), true, r_deg.why);
  }
  void Integer(const char* name, int& v, const Range& r) {
    Add(name, "integer", UnitOf(name), std::to_string(v), RangeText(r), true, r.why);
  }
  void Bool(const char* name, bool& v, const char* why = nullptr) {
    Add(name, "bool", "", v ? "true" : "false", "true or false", true, why);
  }
  void String(const char* name, std::string& v) { Add(name, "string", "", v.empty() ? "\"\"" : v, ""); }
  void Path(const char* name, std::string& v) {
    Add(name, "path", "", v.empty() ? "\"\"" : v, "an existing file, relative to the scene's folder");
  }
  void Choice(const char* name, std::string& v, std::initializer_list<const char*> options, const char* why = nullptr) {
    std::string list;
    for (const char* o : options) list += (list.empty() ? "" : ", ") + std::string(o);
    Add(name, "choice", "", v, "one of " + list, true, why);
  }
  template <class E>
  void Enum(const char* name, E& v, std::initializer_list<std::pair<E, const char*>> options) {
    std::string list, now;
    for (const auto& [value, text] : options) {
      list += (list.empty() ? "" : ", ") + std::string(text);
      if (value == v) now = text;
    }
    Add(name, "choice", "", now, "one of " + list);
  }
  template <int N>
  void Vector(const char* name, Eigen::Matrix<double, N, 1>& v, const Range& r) {
    std::string d = "[";
    for (int i = 0; i < N; ++i) d += (i ? ", " : "") + FormatDouble(v[i]);
    Add(name, "vector of " + std::to_string(N), UnitOf(name), d + "]", "each " + RangeText(r), true, r.why);
  }
  void Numbers(const char* name, std::vector<double>& v, const Range& r) {
    std::string d = "[";
    for (size_t i = 0; i < v.size(); ++i) d += (i ? ", " : "") + FormatDouble(v[i]);
    Add(name, "list of numbers", UnitOf(name), d + "]", "each " + RangeText(r), true, r.why);
  }
  template <class T>
  void Struct(const char* name, T& obj) {
    KeyLister inner(out_, Key(name));
    obj.Serialize(inner);
  }
  template <class T>
  void List(const char* name, std::vector<T>& list) {
    Add(name, "list", "", list.empty() ? "[]" : std::to_string(list.size()) + " elements", "a YAML sequence of mappings");
    T element{};
    KeyLister inner(out_, Key(name) + "[i]");
    element.Serialize(inner);
  }
  void BoatFile(const char* name, BoatParams& b) {
    Add("boat.file", "string", "", "\"\"", "a boat YAML, relative to the scene; the other boat keys override it", false);
    Struct(name, b);
  }

 private:
  std::string Key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }
  void Add(const std::string& name, std::string type, std::string unit, std::string def, std::string range,
           bool relative = true, const char* why = nullptr) {
    out_->push_back({relative ? Key(name) : name, std::move(type), std::move(unit), std::move(def), std::move(range),
                     why ? why : ""});
  }
  std::vector<SceneKey>* out_;
  std::string path_;
};

}  // namespace

std::vector<SceneKey> SceneKeys() {
  std::vector<SceneKey> keys = {
      {"extends", "string", "", "\"\"", "a scene YAML (relative to this one) read first; this file overrides it", ""}};
  Scene s;
  KeyLister lister(&keys, "");
  s.Serialize(lister);
  return keys;
}

std::string SceneReferenceMarkdown() {
  std::string md =
      "# Scene reference\n\n"
      "Every key a scene file (and `--set KEY=VALUE`) accepts, generated from the loader's own table\n"
      "of keys (`tacksim keys --markdown > docs/scene-reference.md`; a test fails when this file is\n"
      "stale). Defaults are those built into tacksim, used when no file sets a key;\n"
      "`scenes/testbed.yaml` sets most of them for the testbed, and scenes that `extends:` it inherit\n"
      "its values. A list's elements are written `[i]` (for `--set`, `wind.blowers[2].speed_mps=3`,\n"
      "or `wind.blowers[*].speed_mps=3` for every element); their defaults are a new element's.\n"
      "Angles are read in degrees. Units follow the keys'\n"
      "suffixes. Lookup from the command line: `tacksim keys [PREFIX]`.\n";
  std::string section;
  for (const SceneKey& k : SceneKeys()) {
    const size_t cut = k.key.find_first_of(".[");
    const std::string top = cut == std::string::npos ? "the file itself" : "`" + k.key.substr(0, cut) + "`";
    if (top != section) {
      section = top;
      md += "\n## " + top + "\n\n| key | type | unit | default | allowed | why |\n|---|---|---|---|---|---|\n";
    }
    std::string range = k.range;
    for (size_t p = 0; (p = range.find('|', p)) != std::string::npos; p += 2) range.replace(p, 1, "\\|");
    md += "| `" + k.key + "` | " + k.type + " | " + k.unit + " | " + k.default_value + " | " + range + " | " + k.why + " |\n";
  }
  return md;
}

namespace {
nlohmann::ordered_json SceneJson(const Scene& s) {
  Scene copy = s;  // Serialize takes references for reading and writing alike
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  JsonWriter w(&j);
  copy.Serialize(w);
  return j;
}
}  // namespace

std::string SceneToJson(const Scene& s) { return SceneJson(s).dump(2); }

std::string SceneSha256(const Scene& s) {
  // a key that came later with a default that changes nothing leaves the scenes before it their
  // identity (summary.json's scene_sha256 of every existing run and batch stays as it was).
  nlohmann::ordered_json j = SceneJson(s);
  if (j["physics"]["preset"] == "default") j["physics"].erase("preset");
  for (auto& o : j["obstacles"])
    if (o["motion"]["kind"] == "none") o.erase("motion");
  if (j["boats"].empty()) j.erase("boats"), j.erase("fleet");
  // the game's times are read only by policy mode moving
  if (j["policy"]["mode"] != "moving") j["policy"].erase("cell_time_s"), j["policy"].erase("cell_time_spread");
  const std::string text = j.dump(2);
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_Digest(text.data(), text.size(), digest, &len, EVP_sha256(), nullptr);
  static const char* kHex = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < len; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 15];
  }
  return hex;
}

std::vector<SceneOverride> ParseOverrides(const std::vector<std::string>& texts) {
  std::vector<SceneOverride> out;
  for (const std::string& t : texts) out.push_back(ParseOverride(t));
  return out;
}

}  // namespace tacksim
