#include "src/output/csv_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> ReadLines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
  return fields;
}

// What the writer promises: the value rounded to 10 significant digits.
double TenDigits(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.10g", v);
  return std::strtod(buffer, nullptr);
}

class CsvWriterTest : public ::testing::Test {
 protected:
  const testing::ScratchDir scratch_{"csv_writer_test"};
  const fs::path dir_ = scratch_.path();
};

TEST_F(CsvWriterTest, HeaderAndRowsRoundTrip) {
  const std::vector<std::string> columns = {"t", "d", "sigma"};
  const std::vector<std::vector<double>> rows = {
      {0.0, 10.0, -0.5},
      {0.1, 1.0 / 3.0, -2.5e-7},
      {12345.678901234567, -9.87654321012345e+20, 6.02214076e23},
      {1e-300, 0.125, -1.0},
  };
  const fs::path path = dir_ / "table.csv";
  CsvWriter csv(path.string(), columns);
  for (const auto& row : rows) csv.WriteRow(row);
  csv.Close();

  const std::vector<std::string> lines = ReadLines(path);
  ASSERT_EQ(lines.size(), rows.size() + 1);
  EXPECT_EQ(lines[0], "t,d,sigma");
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::vector<std::string> fields = Split(lines[r + 1]);
    ASSERT_EQ(fields.size(), columns.size()) << lines[r + 1];
    for (std::size_t c = 0; c < columns.size(); ++c) {
      char* end = nullptr;
      const double value = std::strtod(fields[c].c_str(), &end);
      EXPECT_EQ(*end, '\0') << fields[c];
      EXPECT_EQ(value, TenDigits(rows[r][c])) << "row " << r << " column " << c;
      EXPECT_NEAR(value, rows[r][c], 1e-9 * std::abs(rows[r][c])) << fields[c];
    }
  }
  // Values with at most 10 significant digits come back exactly.
  EXPECT_EQ(lines[1], "0,10,-0.5");
  EXPECT_EQ(std::strtod(Split(lines[4])[1].c_str(), nullptr), 0.125);
}

TEST_F(CsvWriterTest, NonFiniteValuesRoundTrip) {
  const fs::path path = dir_ / "nonfinite.csv";
  CsvWriter csv(path.string(), {"a", "b", "c"});
  csv.WriteRow({std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                -std::numeric_limits<double>::infinity()});
  csv.Close();
  const std::vector<std::string> lines = ReadLines(path);
  ASSERT_EQ(lines.size(), 2u);
  const std::vector<std::string> fields = Split(lines[1]);
  ASSERT_EQ(fields.size(), 3u);
  EXPECT_TRUE(std::isnan(std::strtod(fields[0].c_str(), nullptr)));
  EXPECT_EQ(std::strtod(fields[1].c_str(), nullptr), std::numeric_limits<double>::infinity());
  EXPECT_EQ(std::strtod(fields[2].c_str(), nullptr), -std::numeric_limits<double>::infinity());
}

TEST_F(CsvWriterTest, WrongRowLengthThrowsInvalidArgument) {
  CsvWriter csv((dir_ / "short.csv").string(), {"a", "b", "c"});
  EXPECT_THROW(csv.WriteRow({1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(csv.WriteRow({1.0, 2.0, 3.0, 4.0}), std::invalid_argument);
  EXPECT_THROW(csv.WriteRow({}), std::invalid_argument);
  csv.WriteRow({1.0, 2.0, 3.0});  // still usable; rejected rows wrote nothing
  csv.Close();
  const std::vector<std::string> lines = ReadLines(dir_ / "short.csv");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1], "1,2,3");
}

TEST_F(CsvWriterTest, UnopenablePathThrowsRuntimeErrorNamingThePath) {
  const std::string path = (dir_ / "no_such_directory" / "table.csv").string();
  try {
    CsvWriter csv(path, {"a"});
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hoverguard
