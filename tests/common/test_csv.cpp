// common/csv.hpp: the text of the writers' cells against printf's, and the reader's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "common/csv.hpp"

namespace stickslip::csv {
namespace {

std::string printf_text(const char* format, double x) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

TEST(Csv, NumberCellsAreTheTextOfPrintfFormats) {
  const double values[] = {0.0, -0.0, 1.0, -1.5, 1.0 / 3.0, 123456789.123, 1e-300, 6.02e23, -2.5e-7, 0.1 + 0.2};
  for (double x : values)
    for (int digits : {4, 6, 9, 10, 12, 15}) {
      Buffer g, f;
      general(g, x, digits);
      fixed(f, x, digits);
      EXPECT_EQ(fmt::to_string(g), printf_text(("%." + std::to_string(digits) + "g").c_str(), x)) << x;
      EXPECT_EQ(fmt::to_string(f), printf_text(("%." + std::to_string(digits) + "f").c_str(), x)) << x;
    }
}

TEST(Csv, AValueThatIsNotFiniteIsAnEmptyCell) {
  for (double x : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()}) {
    Buffer g, f;
    general(g, x, 9);
    fixed(f, x, 6);
    EXPECT_EQ(g.size(), 0u);
    EXPECT_EQ(f.size(), 0u);
  }
}

struct Point {
  double x;
  int n;
};

TEST(Csv, HeaderAndRowsComeFromOneColumnList) {
  const Columns<Point> columns = {{"x", [](Buffer& o, const Point& p) { general(o, p.x, 6); }},
                                  {"n", [](Buffer& o, const Point& p) { integer(o, p.n); }}};
  EXPECT_EQ(header(columns), "x,n\n");
  Buffer row;
  append_row(row, columns, Point{0.5, 3});
  append_row(row, columns, Point{std::nan(""), -1});
  EXPECT_EQ(fmt::to_string(row), "0.5,3\n,-1\n");
}

TEST(Csv, SplitKeepsEmptyCells) {
  EXPECT_EQ(split("a,,b"), (std::vector<std::string>{"a", "", "b"}));
  EXPECT_EQ(split("a,"), (std::vector<std::string>{"a", ""}));
  EXPECT_EQ(split(""), (std::vector<std::string>{""}));
}

TEST(Csv, ReaderFindsColumnsKeepsCommentsAndNamesBadRows) {
  std::istringstream in("# made by a test\nx,n\n1,2\n\n# between\n3\n");
  Reader r(in, "t.csv");
  EXPECT_EQ(r.header(), (std::vector<std::string>{"x", "n"}));
  ASSERT_TRUE(r.next());
  EXPECT_EQ(r["n"], "2");
  ASSERT_TRUE(r.next());
  EXPECT_EQ(r["x"], "3");
  try {
    (void)r["n"];
    FAIL() << "a short row was read";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "t.csv:6: short row");
  }
  try {
    (void)r.column("y");
    FAIL() << "a missing column was found";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "t.csv: no column y");
  }
  EXPECT_FALSE(r.next());
  EXPECT_EQ(r.comments(), "# made by a test\n# between\n");
}

}  // namespace
}  // namespace stickslip::csv
