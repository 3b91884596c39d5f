#include "models/param.h"

#include <sstream>

namespace tacksim {

std::string Range::Describe() const {
  std::ostringstream s;
  s.precision(10);
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    s << "must be in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  } else if (has_lo) {
    s << "must be " << (lo_open ? "> " : ">= ") << lo;
  } else if (has_hi) {
    s << "must be " << (hi_open ? "< " : "<= ") << hi;
  } else {
    s << "must be finite";
  }
  return s.str();
}

}  // namespace tacksim
