#pragma once
// the small CSV reading every importer here needs: lines (a byte-order mark and CRLF ends
// accepted) and comma-separated cells (surrounding spaces and double quotes trimmed; no quoted
// commas, which none of the formats read here use).

#include <string>
#include <vector>

namespace tacksim {

/// The lines of a text, without a leading byte-order mark, line ends or trailing empty lines.
std::vector<std::string> CsvLines(const std::string& text);

/// The cells of one line.
std::vector<std::string> CsvCells(const std::string& line);

}  // namespace tacksim
