#include "engine/core/csv.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <unordered_set>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace tb {
namespace {

std::string_view trim(std::string_view s) {
  size_t b = 0;
  size_t e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> out;
  size_t start = 0;
  while (true) {
    size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(trim(line.substr(start)));
      return out;
    }
    out.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

bool isBlank(std::string_view line) { return trim(line).empty(); }

// Quote a field for an error message, shortened so the message stays one line.
std::string shown(std::string_view field) {
  constexpr size_t kMax = 40;
  std::string s(field.substr(0, kMax));
  if (field.size() > kMax) s += "...";
  return "'" + s + "'";
}

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// A decimal number: [+-] (digits [. digits*] | . digits) [(e|E) [+-] digits].
bool IsDecimal(std::string_view f) {
  size_t i = 0;
  const size_t n = f.size();
  if (i < n && (f[i] == '+' || f[i] == '-')) ++i;
  size_t digits = 0;
  while (i < n && IsDigit(f[i])) ++i, ++digits;
  if (i < n && f[i] == '.') {
    ++i;
    while (i < n && IsDigit(f[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < n && (f[i] == 'e' || f[i] == 'E')) {
    ++i;
    if (i < n && (f[i] == '+' || f[i] == '-')) ++i;
    size_t exp = 0;
    while (i < n && IsDigit(f[i])) ++i, ++exp;
    if (exp == 0) return false;
  }
  return i == n;
}

// Why a field is not a decimal number, with the fix.
std::string NotDecimal(std::string_view f) {
  std::string lower;
  for (char c : f) lower += char(std::tolower(static_cast<unsigned char>(c)));
  const std::string bare = lower.substr(lower.find_first_not_of("+-") == std::string::npos ? 0 : lower.find_first_not_of("+-"));
  if (bare == "nan" || bare == "inf" || bare == "infinity")
    return "not a finite number " + shown(f) + "; write a finite decimal number";
  if (bare.rfind("0x", 0) == 0) {
    const std::string text(f);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end == text.c_str() + text.size() && std::isfinite(v)) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      return shown(f) + " is hexadecimal; write it in decimal (" + buf + ")";
    }
    return shown(f) + " is not a decimal number; write it in decimal";
  }
  const size_t e = lower.find('e');
  if (e != std::string::npos && e + 1 <= lower.size() && IsDecimal(std::string_view(f).substr(0, e)) &&
      lower.find_first_of("0123456789", e) == std::string::npos)
    return shown(f) + " has an exponent without digits; write e.g. 1e3, or drop the e";
  return "not a number " + shown(f);
}

}  // namespace

int CsvTable::column(std::string_view name) const {
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

CsvTable ParseCsv(std::string_view text, const std::string& source) {
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF) {
    text.remove_prefix(3);
  }
  CsvTable table;
  std::vector<double> values;
  size_t rows = 0;
  size_t pos = 0;
  int line_no = 0;
  bool have_header = false;
  std::string field_buf;
  while (pos < text.size()) {
    size_t nl = text.find('\n', pos);
    std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos
                                                                          : nl - pos);
    pos = (nl == std::string_view::npos) ? text.size() : nl + 1;
    ++line_no;
    if (isBlank(line)) continue;
    std::vector<std::string_view> fields = splitFields(line);
    if (!have_header) {
      std::unordered_set<std::string> seen;
      for (size_t c = 0; c < fields.size(); ++c) {
        std::string_view f = fields[c];
        if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = trim(f.substr(1, f.size() - 2));
        std::string place = "line " + std::to_string(line_no) + ", column " + std::to_string(c + 1);
        if (f.empty()) ThrowUserError(source, place, "empty column name in the header row");
        std::string name(f);
        if (!seen.insert(name).second) {
          ThrowUserError(source, place, "duplicate column name '" + name + "'");
        }
        table.names.push_back(name);
      }
      table.header_line = line_no;
      have_header = true;
      continue;
    }
    if (fields.size() != table.names.size()) {
      ThrowUserError(source, "line " + std::to_string(line_no),
                     "expected " + std::to_string(table.names.size()) + " columns, got " +
                         std::to_string(fields.size()));
    }
    for (size_t c = 0; c < fields.size(); ++c) {
      const std::string_view f = fields[c];
      double v = 0;
      bool ok = IsDecimal(f);
      if (ok) {
        // from_chars: the same digits in every locale (strtod reads "1,5" under
        // de_DE), and no hexadecimal, inf or nan; a leading '+' it leaves to us
        const std::string_view digits = f.front() == '+' ? f.substr(1) : f;
        const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
        ok = end == digits.data() + digits.size() && (ec == std::errc() || ec == std::errc::result_out_of_range);
        if (ec == std::errc::result_out_of_range) {  // denormal underflow reads as 0; overflow is refused
          field_buf.assign(digits);
          v = std::strtod(field_buf.c_str(), nullptr);
        }
      }
      if (!ok || !std::isfinite(v)) {
        std::string place = "line " + std::to_string(line_no) + ", column " +
                            std::to_string(c + 1) + " ('" + table.names[c] + "')";
        if (f.empty()) ThrowUserError(source, place, "empty field, expected a number");
        ThrowUserError(source, place,
                       ok ? "not a finite number " + shown(f) + " (beyond about 1.8e308); write a finite number"
                          : NotDecimal(f));
      }
      values.push_back(v);
    }
    table.row_lines.push_back(line_no);
    ++rows;
  }
  if (!have_header) {
    ThrowUserError(source, "", "empty file: expected a header row of column names");
  }
  const size_t cols = table.names.size();
  table.data.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < cols; ++c) {
      table.data(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = values[r * cols + c];
    }
  }
  return table;
}

CsvTable ReadCsv(const std::string& path) { return ParseCsv(ReadFile(path), path); }

std::string FormatCsv(const std::vector<std::string>& names, const Eigen::MatrixXd& matrix,
                      int precision) {
  if (static_cast<Eigen::Index>(names.size()) != matrix.cols()) {
    throw std::invalid_argument("FormatCsv: " + std::to_string(names.size()) + " names for " +
                                std::to_string(matrix.cols()) + " columns");
  }
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += ',';
    out += names[i];
  }
  out += '\n';
  char buf[64];
  for (Eigen::Index r = 0; r < matrix.rows(); ++r) {
    for (Eigen::Index c = 0; c < matrix.cols(); ++c) {
      if (c > 0) out += ',';
      std::snprintf(buf, sizeof(buf), "%.*g", precision, matrix(r, c));
      out += buf;
    }
    out += '\n';
  }
  return out;
}

void WriteCsvAtomic(const std::string& path, const std::vector<std::string>& names,
                    const Eigen::MatrixXd& matrix, int precision) {
  WriteFileAtomic(path, FormatCsv(names, matrix, precision));
}

}  // namespace tb
