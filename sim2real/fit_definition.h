#pragma once
// The fit's scene keys, inside sim2real only (fit.h is the interface; fit_definition.cpp has
// these and the objective's terms).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim2real/fit.h"

namespace tacksim {

/// "a.b[3].c" → {"a", "b", "[3]", "c"}.
std::vector<std::string> PathOf(const std::string& key);

/// The element of a resolved scene's JSON at the first `upto` parts of `path`; null when there is none.
const nlohmann::ordered_json* At(const nlohmann::ordered_json& j, const std::vector<std::string>& path, size_t upto);

/// The keys a parameter sets: its `[*]` expanded to every element of the list in `scene`.
std::vector<std::string> Expand(const FitParameter& p, const nlohmann::ordered_json& scene);

/// The scene's --set, gusts off unless asked, then each parameter's keys at its value.
std::vector<SceneOverride> FitOverrides(const FitOptions& o, const std::vector<std::vector<std::string>>& keys,
                                        const std::vector<double>& x);

}  // namespace tacksim
