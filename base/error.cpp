#include "base/error.h"

namespace tacksim {

std::string Where(const std::string& file, int line, int col) {
  if (line <= 0) return file;
  std::string s = file + ":" + std::to_string(line);
  if (col > 0) s += ":" + std::to_string(col);
  return s;
}

void ThrowInputError(const std::string& where, const std::string& key, const std::string& what) {
  throw InputError(where + ": " + (key.empty() ? "" : key + ": ") + what);
}

}  // namespace tacksim
