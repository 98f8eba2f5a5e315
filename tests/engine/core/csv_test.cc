#include "engine/core/csv.h"

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace tb {
namespace {

std::string errorOf(const std::string& text) {
  try {
    ParseCsv(text, "d.csv");
  } catch (const UserError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Csv, ParsesHeaderAndRows) {
  const CsvTable t = ParseCsv("\xEF\xBB\xBFt, \"x\" ,y\r\n0,1.5,-2\r\n\r\n0.1, 2e-3 ,3\n", "d.csv");
  EXPECT_EQ(t.names, (std::vector<std::string>{"t", "x", "y"}));
  ASSERT_EQ(t.data.rows(), 2);
  ASSERT_EQ(t.data.cols(), 3);
  EXPECT_EQ(t.data(0, 1), 1.5);
  EXPECT_EQ(t.data(1, 1), 0.002);
  EXPECT_EQ(t.data(1, 2), 3.0);
  EXPECT_EQ(t.row_lines, (std::vector<int>{2, 4}));
  EXPECT_EQ(t.column("y"), 2);
  EXPECT_EQ(t.column("z"), -1);
}

TEST(Csv, HeaderOnlyIsAnEmptyTable) {
  const CsvTable t = ParseCsv("a,b\n", "d.csv");
  EXPECT_EQ(t.data.rows(), 0);
  EXPECT_EQ(t.data.cols(), 2);
}

TEST(Csv, ErrorsNameFileLineAndColumn) {
  EXPECT_EQ(errorOf("t,x\n0,1\n0.1,abc\n"), "d.csv: line 3, column 2 ('x'): not a number 'abc'");
  EXPECT_EQ(errorOf("t,x\n0,1\n0.1,2,3\n"), "d.csv: line 3: expected 2 columns, got 3");
  EXPECT_EQ(errorOf("t,x\n0,\n"), "d.csv: line 2, column 2 ('x'): empty field, expected a number");
  EXPECT_EQ(errorOf("t,x\n0,nan\n"), "d.csv: line 2, column 2 ('x'): not a finite number 'nan'; write a finite decimal number");
  EXPECT_EQ(errorOf("t,x\n0,1.5.2\n"), "d.csv: line 2, column 2 ('x'): not a number '1.5.2'");
  EXPECT_EQ(errorOf(""), "d.csv: empty file: expected a header row of column names");
  EXPECT_EQ(errorOf("\n  \n"), "d.csv: empty file: expected a header row of column names");
  EXPECT_EQ(errorOf("t,x,t\n"), "d.csv: line 1, column 3: duplicate column name 't'");
  EXPECT_EQ(errorOf("t,,x\n"), "d.csv: line 1, column 2: empty column name in the header row");
}

// strtod reads hexadecimal floats (0x1p3 is 8), hexadecimal integers, inf and
// nan; a hand-edited table means decimal numbers, so the rest is refused with
// the decimal to write.
TEST(Csv, OnlyDecimalNumbersAreNumbers) {
  EXPECT_EQ(errorOf("t,x\n0,0x1p3\n"), "d.csv: line 2, column 2 ('x'): '0x1p3' is hexadecimal; write it in decimal (8)");
  EXPECT_EQ(errorOf("t,x\n0,1\n0.1,0x10\n"), "d.csv: line 3, column 2 ('x'): '0x10' is hexadecimal; write it in decimal (16)");
  EXPECT_EQ(errorOf("t,x\n-0X1.8p1,0\n"), "d.csv: line 2, column 1 ('t'): '-0X1.8p1' is hexadecimal; write it in decimal (-3)");
  EXPECT_EQ(errorOf("t,x\n0,inf\n"), "d.csv: line 2, column 2 ('x'): not a finite number 'inf'; write a finite decimal number");
  EXPECT_EQ(errorOf("t,x\n0,-Infinity\n"),
            "d.csv: line 2, column 2 ('x'): not a finite number '-Infinity'; write a finite decimal number");
  EXPECT_EQ(errorOf("t,x\n0,NaN\n"), "d.csv: line 2, column 2 ('x'): not a finite number 'NaN'; write a finite decimal number");
  EXPECT_EQ(errorOf("t,x\n0,1e\n"), "d.csv: line 2, column 2 ('x'): '1e' has an exponent without digits; write e.g. 1e3, or drop the e");
  EXPECT_EQ(errorOf("t,x\n0,2.5E+\n"), "d.csv: line 2, column 2 ('x'): '2.5E+' has an exponent without digits; write e.g. 1e3, or drop the e");
  EXPECT_EQ(errorOf("t,x\n0,1e400\n"),
            "d.csv: line 2, column 2 ('x'): not a finite number '1e400' (beyond about 1.8e308); write a finite number");
  EXPECT_EQ(errorOf("t,x\n0,.\n"), "d.csv: line 2, column 2 ('x'): not a number '.'");
  EXPECT_EQ(errorOf("t,x\n0,1 2\n"), "d.csv: line 2, column 2 ('x'): not a number '1 2'");
  // every decimal spelling still reads, to the double strtod gives
  const CsvTable t = ParseCsv("a,b,c,d,e,f,g\n+1.5,-.25,3.,1e-3,2E+2,0.1,4.9e-324\n", "d.csv");
  EXPECT_EQ(t.data(0, 0), 1.5);
  EXPECT_EQ(t.data(0, 1), -0.25);
  EXPECT_EQ(t.data(0, 2), 3.0);
  EXPECT_EQ(t.data(0, 3), 1e-3);
  EXPECT_EQ(t.data(0, 4), 200.0);
  EXPECT_EQ(t.data(0, 5), std::strtod("0.1", nullptr));
  EXPECT_EQ(t.data(0, 6), std::strtod("4.9e-324", nullptr));  // the smallest denormal
  EXPECT_EQ(ParseCsv("\n\nt\n0\n", "d.csv").header_line, 3);
}

TEST(Csv, MissingFileIsAUserError) {
  const std::string path = ::testing::TempDir() + "/csv_test_missing.csv";
  try {
    ReadCsv(path);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot open", 0), 0u);
  }
}

TEST(Csv, WriteAtomicRoundTrips) {
  const std::string path = ::testing::TempDir() + "/csv_test_roundtrip.csv";
  Eigen::MatrixXd m(2, 3);
  m << 0.0, 1.0 / 3.0, -2.5e-7, 1.0, 2.0, 1e10;
  WriteCsvAtomic(path, {"t", "a", "b"}, m, 17);
  const CsvTable t = ReadCsv(path);
  EXPECT_EQ(t.names, (std::vector<std::string>{"t", "a", "b"}));
  EXPECT_EQ(t.data, m);  // 17 significant digits round-trip doubles exactly
  EXPECT_EQ(FormatCsv({"a"}, Eigen::MatrixXd::Constant(1, 1, 0.125), 3), "a\n0.125\n");
  EXPECT_THROW(FormatCsv({"a", "b"}, Eigen::MatrixXd::Zero(1, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace tb
