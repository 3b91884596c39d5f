#pragma once
// numbers as text in output files.

#include <string>

namespace tacksim {

/// The shortest text that reads back to the same double ("inf", "-inf", "nan" for those), so
/// that identical runs give identical bytes.
std::string FormatDouble(double v);

/// `digits` decimals ("%.*f"); empty for a value that is not finite.
std::string FormatFixed(double v, int digits);

}  // namespace tacksim
