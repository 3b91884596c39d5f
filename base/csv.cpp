#include "base/csv.h"

namespace tacksim {

std::vector<std::string> CsvLines(const std::string& text) {
  std::vector<std::string> out;
  size_t pos = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  while (pos <= text.size()) {
    size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    std::string l = text.substr(pos, nl - pos);
    if (!l.empty() && l.back() == '\r') l.pop_back();
    out.push_back(std::move(l));
    pos = nl + 1;
  }
  while (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

std::vector<std::string> CsvCells(const std::string& line) {
  std::vector<std::string> f(1);
  for (char ch : line) {
    if (ch == ',') f.emplace_back();
    else f.back() += ch;
  }
  for (std::string& s : f) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '"')) s.erase(s.begin());
    while (!s.empty() && (s.back() == ' ' || s.back() == '"')) s.pop_back();
  }
  return f;
}

}  // namespace tacksim
