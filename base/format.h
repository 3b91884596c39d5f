#pragma once
// numbers as text in output files.

#include <cstddef>
#include <string>
#include <string_view>

namespace tacksim {

/// The shortest text that reads back to the same double ("inf", "-inf", "nan" for those), so
/// that identical runs give identical bytes.
std::string FormatDouble(double v);

/// The most characters FormatDouble writes ("-2.2250738585072014e-308").
inline constexpr size_t kMaxDoubleChars = 24;

/// FormatDouble's text written at `out`, which has room for kMaxDoubleChars; returns its end.
/// For writers that put many numbers into one buffer.
char* WriteDouble(char* out, double v);

/// `digits` decimals ("%.*f"); empty for a value that is not finite.
std::string FormatFixed(double v, int digits);

/// `text` read as a finite decimal number (a sign, digits, a point, an exponent; no hex, inf,
/// nan, spaces or NUL bytes) into `*v`; whether it was one, whole. How tacksim reads a number
/// from any file or flag.
bool ParseDecimal(std::string_view text, double* v);

/// The most characters of a value read from a file that an error line quotes.
inline constexpr size_t kMaxQuoted = 40;

/// A value read from a file, as an error line quotes it: in single quotes, cut to kMaxQuoted
/// characters (then "..."), a control character shown as '?'. A 10 MB field or a line of a
/// password file gives a short line, never the field.
std::string Quoted(std::string_view value);

/// The most characters of an error line (a path or an argument may be anything).
inline constexpr size_t kMaxErrorLine = 600;

/// `text` as one line of an error: each control character (a line break in an argument or a
/// path) shown as '?', cut to kMaxErrorLine characters (then "...").
std::string OneLine(std::string_view text);

}  // namespace tacksim
