// tacksim keys: every key a scene file and --set accept, from the loader's own table.

#include <algorithm>
#include <cstdio>
#include <memory>

#include "base/error.h"
#include "base/suggest.h"
#include "cli/commands.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

struct KeysArgs {
  std::string prefix;
  bool markdown = false;
};

int RunKeys(const KeysArgs& a) {
  if (a.markdown) {
    std::fputs(SceneReferenceMarkdown().c_str(), stdout);
    return 0;
  }
  const std::vector<SceneKey> keys = SceneKeys();
  std::vector<SceneKey> shown;
  for (const SceneKey& k : keys)
    if (k.key.rfind(a.prefix, 0) == 0) shown.push_back(k);
  if (shown.empty()) {
    // the sections and keys, each cut at its dots: boat, boat.sail, boat.sail.area_m2, …
    std::vector<std::string> all;
    for (const SceneKey& k : keys) {
      std::vector<std::string> cuts = {k.key};
      for (size_t p = k.key.find('.'); p != std::string::npos; p = k.key.find('.', p + 1)) cuts.push_back(k.key.substr(0, p));
      for (const std::string& c : cuts)
        if (std::find(all.begin(), all.end(), c) == all.end()) all.push_back(c);
    }
    const std::string near = ClosestMatch(a.prefix, all);
    throw InputError("keys: no key starts with '" + a.prefix + "'" + (near.empty() ? "" : " (did you mean " + near + "?)"));
  }
  // columns padded by characters shown, not bytes (m², °).
  const auto width = [](const std::string& t) {
    return static_cast<size_t>(std::count_if(t.begin(), t.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
  };
  size_t w[4] = {3, 4, 4, 7};
  for (const SceneKey& k : shown) {
    const std::string* cells[4] = {&k.key, &k.type, &k.unit, &k.default_value};
    for (int i = 0; i < 4; ++i) w[i] = std::max(w[i], width(*cells[i]));
  }
  const auto row = [&](const std::string& k, const std::string& t, const std::string& u, const std::string& d,
                       const std::string& r) {
    std::string line;
    const std::string* cells[4] = {&k, &t, &u, &d};
    for (int i = 0; i < 4; ++i) line += *cells[i] + std::string(w[i] - width(*cells[i]) + 2, ' ');
    std::printf("%s%s\n", line.c_str(), r.c_str());
  };
  row("key", "type", "unit", "default", "allowed");
  for (const SceneKey& k : shown) row(k.key, k.type, k.unit, k.default_value, k.range + (k.why.empty() ? "" : ": " + k.why));
  return 0;
}

}  // namespace

Command AddKeysCommand(CLI::App& app) {
  auto a = std::make_shared<KeysArgs>();
  CLI::App* k = app.add_subcommand("keys", "every key a scene file and --set accept: type, unit, default, allowed values and why");
  k->add_option("prefix", a->prefix, "only the keys that start with this (boat.sail, wind.blowers[i])");
  k->add_flag("--markdown", a->markdown, "the whole table as Markdown (docs/scene-reference.md)");
  return {k, [a](const MpiContext&) { return RunKeys(*a); }};
}

}  // namespace tacksim
