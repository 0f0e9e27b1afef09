#include "src/mission/stick_profile_csv.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

const std::string kData = std::string(HOVERGUARD_SOURCE_DIR) + "/tests/mission/data";

std::string ParseError(const std::string& text) {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> v;
  try {
    ParseStickProfileCsv(text, "p.csv", &t, &v);
  } catch (const StickProfileCsvError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(StickProfileCsv, ReadsSamplesSkippingCommentsAndBlankLines) {
  std::vector<double> t = {99};
  std::vector<Eigen::Vector3d> v(5, Eigen::Vector3d::Ones());
  ParseStickProfileCsv("# a comment\n\n t , vx, vy ,vz\r\n0,1,2,3\r\n  # another\n0.5, -1.5e-1 ,+2,.25\n\n",
                       "p.csv", &t, &v);
  ASSERT_EQ(t, (std::vector<double>{0, 0.5}));
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(v[1], Eigen::Vector3d(-0.15, 2, 0.25));
}

TEST(StickProfileCsv, LoadsAFile) {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> v;
  LoadStickProfileCsv(kData + "/profile.csv", &t, &v);
  ASSERT_EQ(t, (std::vector<double>{0, 2.5, 5}));
  EXPECT_EQ(v[0], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(v[1], Eigen::Vector3d(2, 0.5, -0.25));
  EXPECT_EQ(v[2], Eigen::Vector3d(0, -1, 0));
}

TEST(StickProfileCsv, BadFilesAreRefusedNamingFileLineAndValue) {
  const std::string h = "t,vx,vy,vz\n";  // line 1
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "p.csv: empty: expected a header t,vx,vy,vz"},
      {"# only a comment\n", "p.csv: empty"},
      {h, "p.csv:1: no samples after the header"},
      {"t,u,v,w\n0,0,0,0\n", "p.csv:1: header = \"t,u,v,w\": expected exactly t,vx,vy,vz"},
      {"0,1,0,0\n", "p.csv:1: header = \"0,1,0,0\": expected exactly t,vx,vy,vz"},
      {h + "0,1,0\n", "p.csv:2: expected 4 columns (t,vx,vy,vz), found 3 in \"0,1,0\""},
      {h + "0,1,0,0,0\n", "p.csv:2: expected 4 columns (t,vx,vy,vz), found 5"},
      {h + "0,1,0,0\n1,fast,0,0\n", "p.csv:3: vx = \"fast\": expected a decimal number"},
      {h + "0,1,,0\n", "p.csv:2: vy = \"\": expected a decimal number"},
      {h + "0,1,0,nan\n", "p.csv:2: vz = \"nan\": expected a decimal number"},
      {h + "inf,1,0,0\n", "p.csv:2: t = \"inf\": expected a decimal number"},
      {h + "0,0x10,0,0\n", "p.csv:2: vx = \"0x10\": expected a decimal number"},
      {h + "0,1e999,0,0\n", "p.csv:2: vx = \"1e999\": must be a finite number"},
      {h + "0,1,0,0\n2,1,0,0\n1.5,0,0,0\n", "p.csv:4: t = 1.5: must be > the previous t = 2"},
      {h + "0,1,0,0\n0,1,0,0\n", "p.csv:3: t = 0: must be > the previous t = 0"},
      {h + "-1,1,0,0\n", "p.csv:2: t = -1: must be >= 0"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string message = ParseError(text);
    EXPECT_NE(message.find(expected), std::string::npos)
        << "text: " << text << "\n  message:  " << message << "\n  expected: " << expected;
  }
}

TEST(StickProfileCsv, MissingOrUnreadableFilesAreRefused) {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> v;
  try {
    LoadStickProfileCsv(kData + "/no_such.csv", &t, &v);
    FAIL() << "no error";
  } catch (const StickProfileCsvError& e) {
    EXPECT_EQ(std::string(e.what()), kData + "/no_such.csv: no such file");
    EXPECT_EQ(e.line(), 0);
  }
  try {
    LoadStickProfileCsv(kData, &t, &v);
    FAIL() << "no error";
  } catch (const StickProfileCsvError& e) {
    EXPECT_EQ(std::string(e.what()), kData + ": not a regular file");
  }
  try {
    LoadStickProfileCsv(kData + "/profile_bad_value.csv", &t, &v);
    FAIL() << "no error";
  } catch (const StickProfileCsvError& e) {
    EXPECT_EQ(e.file(), kData + "/profile_bad_value.csv");
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(std::string(e.what()),
              kData + "/profile_bad_value.csv:3: vx = \"fast\": expected a decimal number");
  }
}

}  // namespace
}  // namespace hoverguard
