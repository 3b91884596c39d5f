#pragma once
// the one error for bad input (a file, a flag, a value), and the one way of saying where it is:
// `file:line:col: key.path: what is wrong`. The command prints what() and exits with status 2.

#include <stdexcept>
#include <string>

namespace tacksim {

/// Bad input. `what()` is one line naming the culprit (`scenes/x.yaml:12:3: pool.width_m: must be > 0`).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "file:line:col" (1-based); "file:line" when `col` is 0; "file" when `line` is 0.
std::string Where(const std::string& file, int line = 0, int col = 0);

/// Throws InputError "where: key: what" ("where: what" without a key).
[[noreturn]] void ThrowInputError(const std::string& where, const std::string& key, const std::string& what);

}  // namespace tacksim
