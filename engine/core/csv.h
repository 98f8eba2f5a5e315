// Numeric CSV tables: a header row of column names, then rows of numbers.
// Used for demonstrations, rollouts and joint recordings; errors name the
// file, line and column so a user can fix a broken file.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace tb {

// A parsed table: names.size() == data.cols(), one data row per CSV row.
struct CsvTable {
  std::vector<std::string> names;
  Eigen::MatrixXd data;         // rows x cols
  std::vector<int> row_lines;   // 1-based line in the file of each data row (for errors)
  int header_line = 1;          // 1-based line of the header row

  // Index of the column called `name`, or -1.
  int column(std::string_view name) const;
};

// Reads `path`. The first non-blank line is the header (names trimmed, optional
// double quotes removed); every later non-blank line must hold exactly as many
// comma-separated finite decimal numbers ([+-]digits[.digits][e[+-]digits],
// read the same in every locale): no hexadecimal (0x10, 0x1p3), inf, nan or
// a cut-off exponent (1e). Accepts CRLF line ends and a UTF-8 BOM.
// Throws UserError "PATH: line N, column M ('name'): not a number 'abc'",
// "PATH: line N, column M ('name'): '0x10' is hexadecimal; write it in decimal (16)",
// "PATH: line N: expected K columns, got J", "PATH: empty file: ..." and
// "PATH: cannot open: ..." for a missing file. Zero data rows is not an error.
CsvTable ReadCsv(const std::string& path);

// Same as ReadCsv on text already in memory; `source` names it in errors.
CsvTable ParseCsv(std::string_view text, const std::string& source);

// Formats a table as CSV text with `precision` significant digits.
// names.size() must equal matrix.cols() (throws std::invalid_argument if not).
std::string FormatCsv(const std::vector<std::string>& names, const Eigen::MatrixXd& matrix,
                      int precision = 10);

// Writes FormatCsv(...) to `path` through WriteFileAtomic (temp file + rename).
void WriteCsvAtomic(const std::string& path, const std::vector<std::string>& names,
                    const Eigen::MatrixXd& matrix, int precision = 10);

}  // namespace tb
