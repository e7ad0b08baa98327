#include "twinsight/dataset/csv.hpp"

#include <gtest/gtest.h>

namespace twinsight::dataset {
namespace {

TEST(Csv, ReadsByColumnName) {
  const CsvTable t = CsvTable::parse("a,b, c\n1,2.5,x\n-3,4e2,y\n", "t.csv");
  ASSERT_EQ(t.rows(), 2U);
  EXPECT_EQ(t.integer(1, "a"), -3);
  EXPECT_DOUBLE_EQ(t.number(1, "b"), 400.0);
  EXPECT_EQ(t.text(0, "c"), "x");
}

TEST(Csv, ErrorsNameFileAndPlace) {
  EXPECT_THROW(CsvTable::parse("", "e.csv"), std::runtime_error);
  try {
    CsvTable::parse("a,b\n1\n", "w.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("w.csv: line 2"), std::string::npos);
  }
  const CsvTable t = CsvTable::parse("a\nxyz\n", "n.csv");
  try {
    (void)t.number(0, "a");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("n.csv: data row 1, column 'a'"), std::string::npos);
  }
  EXPECT_THROW((void)t.number(0, "missing"), std::runtime_error);
}

}  // namespace
}  // namespace twinsight::dataset
