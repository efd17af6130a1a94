#include "lieslam/io/csv.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace lieslam {
namespace {

// "timestamp [ns]" -> "timestamp".
std::string ColumnNameOf(const std::string& field) {
  std::string name = field;
  const size_t bracket = name.find('[');
  if (bracket != std::string::npos) name = name.substr(0, bracket);
  return TrimmedField(name);
}

}  // namespace

CsvTable::CsvTable(std::istream& in, const std::string& name) : name_(name) {
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.size() > kMaxLineLength) {
      Fail(number, "line longer than " + std::to_string(kMaxLineLength) +
                       " bytes");
    }
    if (TrimmedField(line).empty()) continue;
    if (header_line_ == 0) {
      header_line_ = number;
      const std::string header = TrimmedField(line);
      for (const std::string& field :
           SplitFields(header[0] == '#' ? header.substr(1) : header)) {
        const std::string column = ColumnNameOf(field);
        if (column.empty()) Fail(number, "empty column name in the header");
        columns_.push_back(column);
      }
      continue;
    }
    if (rows_.size() >= kMaxRows) {
      Fail(number, "more than " + std::to_string(kMaxRows) + " rows");
    }
    rows_.push_back({number, SplitFields(line)});
  }
  if (in.bad()) Fail(0, "read error");
  if (header_line_ == 0) Fail(0, "no header line (the file is empty)");
}

CsvTable CsvTable::Read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open");
  return CsvTable(in, path);
}

int CsvTable::Find(const std::string& column) const {
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i] == column) return static_cast<int>(i);
  }
  return -1;
}

int CsvTable::Require(const std::string& column) const {
  const int index = Find(column);
  if (index < 0) Fail(header_line_, "missing column '" + column + "'");
  return index;
}

void CsvTable::ExpectFieldCount(size_t count) const {
  for (const Row& row : rows_) {
    if (row.fields.size() != count) {
      Fail(row.line, "expected " + std::to_string(count) + " fields, got " +
                         std::to_string(row.fields.size()));
    }
  }
}

std::string CsvTable::ColumnName(int column) const {
  return column >= 0 && column < static_cast<int>(columns_.size())
             ? "'" + PrintableField(columns_[column]) + "'"
             : std::to_string(column + 1);
}

std::int64_t CsvTable::Int64(const Row& row, int column) const {
  if (column < 0 || column >= static_cast<int>(row.fields.size())) {
    Fail(row.line, "missing column " + ColumnName(column));
  }
  const std::string& field = row.fields[column];
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(field.c_str(), &end, 10);
  if (field.empty() || *end != '\0' || errno == ERANGE) {
    Fail(row.line, "column " + ColumnName(column) + ": '" +
                       PrintableField(field) + "' is not an integer");
  }
  return value;
}

double CsvTable::Double(const Row& row, int column) const {
  if (column < 0 || column >= static_cast<int>(row.fields.size())) {
    Fail(row.line, "missing column " + ColumnName(column));
  }
  const std::string& field = row.fields[column];
  char* end = nullptr;
  const double value = std::strtod(field.c_str(), &end);
  if (field.empty() || *end != '\0') {
    Fail(row.line, "column " + ColumnName(column) + ": '" +
                       PrintableField(field) + "' is not a number");
  }
  if (!std::isfinite(value)) {
    Fail(row.line, "column " + ColumnName(column) + ": '" +
                       PrintableField(field) + "' is not finite");
  }
  return value;
}

double CsvTable::Positive(const Row& row, int column) const {
  const double value = Double(row, column);
  if (!(value > 0.0)) {
    Fail(row.line, "column " + ColumnName(column) + " must be positive, got " +
                       PrintableField(row.fields[column]));
  }
  return value;
}

void CsvTable::Fail(int line, const std::string& message) const {
  throw InputError(name_, line, message);
}

std::string TrimmedField(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const size_t last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    fields.push_back(TrimmedField(line.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string CsvDouble(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

}  // namespace lieslam
