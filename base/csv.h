#pragma once
// the CSV every importer here reads (RFC 4180 and what spreadsheets write): quoted fields with
// embedded commas, doubled quotes and line breaks; a leading byte-order mark; LF or CRLF ends.
// A small reader with its own tests: Debian's one C CSV library (libcsv) was last released in
// 2011 and its callback interface would be longer than this.

#include <string>
#include <vector>

namespace tacksim {

/// One record and the 1-based line of the file it starts on.
struct CsvRow {
  int line = 0;
  std::vector<std::string> cells;
};

/// The records of `text`. Unquoted cells lose surrounding spaces; quoted ones keep everything
/// between their quotes. Empty lines are skipped. An unterminated quote throws InputError
/// naming `path` and the line it opened on.
std::vector<CsvRow> ReadCsv(const std::string& text, const std::string& path);

/// The cells of one line (a record without line breaks), as ReadCsv reads them.
std::vector<std::string> CsvCells(const std::string& line);

/// `cell` as a CSV field that ReadCsv reads back to it: quoted (quotes doubled) when it holds a
/// comma, a quote, a line break or surrounding spaces.
std::string CsvField(const std::string& cell);

}  // namespace tacksim
