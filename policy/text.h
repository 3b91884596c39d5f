#pragma once
// text helpers shared by policy/'s writers.

#include <charconv>
#include <string>

namespace tacksim {

/// The shortest text that reads back as the same double, so that a file's bytes depend only on
/// the values in it.
inline std::string ShortestText(double v) {
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

}  // namespace tacksim
