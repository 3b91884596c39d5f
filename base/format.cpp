#include "base/format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace tacksim {

char* WriteDouble(char* out, double v) {
  // to_chars writes "inf" and "-inf" itself, and a NaN with its sign: one "nan" for every NaN.
  if (std::isnan(v)) return std::copy_n("nan", 3, out);
  return std::to_chars(out, out + kMaxDoubleChars, v).ptr;
}

std::string FormatDouble(double v) {
  char buf[kMaxDoubleChars];
  return std::string(buf, WriteDouble(buf, v));
}

std::string FormatFixed(double v, int digits) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string OneLine(std::string_view text) {
  std::string out;
  for (const char c : text.substr(0, kMaxErrorLine)) out += static_cast<unsigned char>(c) < 0x20 || c == 0x7F ? '?' : c;
  return text.size() > kMaxErrorLine ? out + "..." : out;
}

bool ParseDecimal(std::string_view text, double* v) {
  // from_chars reads what strtod reads but hex (chars_format::general), a leading '+' and spaces;
  // inf and nan it reads too, and they are refused as not finite.
  if (!text.empty() && text[0] == '+') {
    text.remove_prefix(1);
    if (!text.empty() && text[0] == '-') return false;
  }
  double x = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x, std::chars_format::general);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(x)) return false;
  *v = x;
  return true;
}

std::string Quoted(std::string_view value) {
  std::string out = "'";
  size_t chars = 0, i = 0;
  for (; i < value.size() && chars < kMaxQuoted; ++chars) {
    const unsigned char c = static_cast<unsigned char>(value[i]);
    // one UTF-8 character whole (its continuation bytes with it), or a '?' for a control byte.
    size_t n = c < 0x80 ? 1 : c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 1;
    n = std::min(n, value.size() - i);
    if (c < 0x20 || c == 0x7F || (c >= 0x80 && c < 0xC0)) out += '?';
    else out.append(value.data() + i, n);
    i += (c >= 0x80 && c < 0xC0) ? 1 : n;
  }
  if (i < value.size()) out += "...";
  return out + "'";
}

}  // namespace tacksim
