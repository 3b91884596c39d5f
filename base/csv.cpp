#include "base/csv.h"

#include "base/error.h"

namespace tacksim {
namespace {

void Trim(std::string* s) {
  const size_t b = s->find_first_not_of(" \t");
  if (b == std::string::npos) {
    s->clear();
    return;
  }
  s->erase(0, b);
  s->erase(s->find_last_not_of(" \t") + 1);
}

// parses one record from text[*pos]; leaves *pos after its line end and counts the lines it spans.
// Returns false at an unterminated quote.
bool Record(const std::string& text, size_t* pos, int* lines, std::vector<std::string>* cells) {
  cells->assign(1, std::string());
  bool quoted = false;  // inside quotes
  bool was_quoted = false;  // the current cell had quotes: keep its spaces
  std::string* cell = &cells->back();
  size_t i = *pos;
  const auto end_cell = [&] {
    if (!was_quoted) Trim(cell);
    was_quoted = false;
  };
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        *cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++*lines;
        *cell += c;
      }
    } else if (c == '"') {
      if (!was_quoted) cell->clear();  // spaces before an opening quote are not part of the cell
      quoted = was_quoted = true;
    } else if (c == ',') {
      end_cell();
      cells->emplace_back();
      cell = &cells->back();
    } else if (c == '\n' || (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n')) {
      i += c == '\r' ? 2 : 1;
      ++*lines;
      break;
    } else if (!was_quoted || c != ' ') {
      *cell += c;  // text after a closing quote (other than spaces) is kept, as spreadsheets do
    }
  }
  if (quoted) return false;
  end_cell();
  *pos = i;
  return true;
}

}  // namespace

std::vector<CsvRow> ReadCsv(const std::string& text, const std::string& path) {
  std::vector<CsvRow> rows;
  size_t pos = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  int line = 1;
  while (pos < text.size()) {
    CsvRow r;
    r.line = line;
    const bool empty = text[pos] == '\n' || text.compare(pos, 2, "\r\n") == 0;
    if (!Record(text, &pos, &line, &r.cells))
      throw InputError(Where(path, r.line) + ": a quoted field is never closed");
    if (!empty) rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<std::string> CsvCells(const std::string& line) {
  std::vector<std::string> cells;
  size_t pos = 0;
  int lines = 0;
  if (!Record(line, &pos, &lines, &cells)) cells.back().insert(0, "\"");  // an open quote is taken as text
  return cells;
}

std::string CsvField(const std::string& cell) {
  const bool plain = cell.find_first_of(",\"\r\n") == std::string::npos &&
                     (cell.empty() || (cell.front() != ' ' && cell.back() != ' ' && cell.front() != '\t' && cell.back() != '\t'));
  if (plain) return cell;
  std::string q = "\"";
  for (const char c : cell) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace tacksim
