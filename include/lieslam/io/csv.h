// Comma-separated files with one header line, as the ASL dataset layout
// (EuRoC, TUM-VI, Kalibr's export) and lieslam's fix files write them. The
// header may start with '#'; each column name is trimmed and a trailing unit
// in brackets dropped ("#timestamp [ns]" names the column "timestamp").
// Every error is an InputError "FILE:LINE: what".
#ifndef LIESLAM_IO_CSV_H_
#define LIESLAM_IO_CSV_H_

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "lieslam/io/input_error.h"

namespace lieslam {

class CsvTable {
 public:
  struct Row {
    int line = 0;
    std::vector<std::string> fields;
  };

  // Reads the whole stream; `name` is the file name of the messages. Blank
  // lines are skipped; a file without a header line is an error. Lines of
  // more than kMaxLineLength bytes, and more than kMaxRows rows, are refused
  // (no reader of this layout needs them; a hostile file cannot exhaust
  // memory).
  CsvTable(std::istream& in, const std::string& name);
  // Opens `path`; InputError "PATH: cannot open" when it cannot.
  static CsvTable Read(const std::string& path);

  static constexpr size_t kMaxLineLength = 4096;
  static constexpr size_t kMaxRows = 50000000;

  const std::string& name() const { return name_; }
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<Row>& rows() const { return rows_; }
  int header_line() const { return header_line_; }
  // The index of the column, or -1.
  int Find(const std::string& column) const;
  // The index of the column; InputError at the header line naming it when
  // absent.
  int Require(const std::string& column) const;
  // Each row has exactly `count` fields; InputError at the first that does
  // not.
  void ExpectFieldCount(size_t count) const;

  // Field parsers: the whole field (spaces around it allowed) must be the
  // number; a double must be finite. InputError at the row's line naming the
  // column otherwise.
  std::int64_t Int64(const Row& row, int column) const;
  double Double(const Row& row, int column) const;
  // Double(), which must be > 0.
  double Positive(const Row& row, int column) const;
  [[noreturn]] void Fail(int line, const std::string& message) const;

 private:
  std::string ColumnName(int column) const;

  std::string name_;
  int header_line_ = 0;
  std::vector<std::string> columns_;
  std::vector<Row> rows_;
};

// `text` without leading and trailing spaces, tabs and carriage returns.
std::string TrimmedField(const std::string& text);
// The comma-separated fields of one line, each trimmed; empty fields are
// kept ("1,,2" has three), so that a reader can refuse them.
std::vector<std::string> SplitFields(const std::string& line);

// Writes a double so that it reads back bit for bit (%.17g).
std::string CsvDouble(double value);

}  // namespace lieslam

#endif  // LIESLAM_IO_CSV_H_
