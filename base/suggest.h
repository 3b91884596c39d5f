#pragma once
// "did you mean": the closest of a set of names to a mistyped one.

#include <string>
#include <vector>

namespace tacksim {

/// Levenshtein distance (insertions, deletions, substitutions; a swap of neighbours counts one).
int EditDistance(const std::string& a, const std::string& b);

/// The candidate closest to `word` by EditDistance, if within max(2, |word| / 3) edits, else "".
/// Ties go to the first candidate.
std::string ClosestMatch(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace tacksim
