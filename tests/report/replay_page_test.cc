// The pages are self-contained: nothing is fetched (no http(s) or protocol-relative src/href,
// no <link>, no import), and inlined text cannot close its <script> early.
#include "src/report/replay_page.h"

#include <cmath>
#include <regex>

#include <gtest/gtest.h>

#include "src/report/batch_page.h"

namespace hoverguard {
namespace {

void ExpectSelfContained(const std::string& html) {
  const std::regex fetched(R"((src|href)\s*=\s*["']?\s*(https?:)?//)", std::regex::icase);
  EXPECT_FALSE(std::regex_search(html, fetched));
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("import("), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("/*HG:"), std::string::npos);  // every placeholder filled
}

TEST(ReplayPageTest, SelfContainedWithThreeJsInlined) {
  // A minimal document: the page's script is not run here (tests/report/ browser test does).
  const std::string doc = R"({"format":"hoverguard-replay","name":"</script><script>alert(1)</script>"})";
  const std::string html = ReplayPageHtml(doc);
  ExpectSelfContained(html);
  EXPECT_NE(html.find("REVISION=\"111\""), std::string::npos) << "three.js r111 inlined";
  EXPECT_NE(html.find("OrbitControls"), std::string::npos);
  EXPECT_NE(html.find(R"(<\/script><script>alert(1)<\/script>)"), std::string::npos);
  EXPECT_EQ(html.find("alert(1)</script>"), std::string::npos);
  // Exactly the template's five scripts close (three, controls, data, page, nothing injected).
  std::size_t closes = 0;
  for (std::size_t at = html.find("</script>"); at != std::string::npos; at = html.find("</script>", at + 1)) ++closes;
  EXPECT_EQ(closes, 4u);
}

TEST(ReplayPageTest, BatchPageSelfContained) {
  const std::vector<std::string> lines = {
      R"({"index":0,"law":"hua","perception_mode":"lidar","completed":true,"collided":true,"min_clearance_m":-0.01,"collision":{"obstacle":"</script>"}})",
      R"({"index":1,"law":"hua","perception_mode":"lidar","completed":true,"collided":false,"min_clearance_m":0.5})"};
  const std::string html = BatchPageHtml("t", lines, SelectRunsToReplay(lines));
  ExpectSelfContained(html);
  EXPECT_EQ(html.find("\"obstacle\":\"</script>"), std::string::npos);
}

TEST(ReplayPageTest, FillTemplateReplacesOnceAndRefusesAMissingPlaceholder) {
  EXPECT_EQ(FillTemplate("a[X]b[Y]c", {{"[Y]", "[X]"}, {"[X]", "1"}}), "a1b[X]c");
  EXPECT_THROW(FillTemplate("abc", {{"[X]", "1"}}), std::logic_error);
  EXPECT_EQ(ScriptSafe("a</b</"), "a<\\/b<\\/");
}

TEST(BatchPageTest, SelectsCollidedThenTheLowestClearancesAndGroupsWithWilson) {
  std::vector<std::string> lines;
  const double clearance[] = {0.9, 0.2, 0.5, 0.1, 0.7, 0.3, 0.8, 0.05};
  for (int i = 0; i < 8; ++i) {
    const bool collided = i == 2 || i == 6;
    lines.push_back("{\"index\":" + std::to_string(i) + ",\"law\":\"" + (i % 2 ? "none" : "hua") +
                    "\",\"perception_mode\":\"" + (i < 4 ? "lidar" : "oracle") +
                    "\",\"completed\":" + (i == 7 ? "false" : "true") + ",\"collided\":" +
                    (collided ? "true" : "false") + ",\"min_clearance_m\":" +
                    (collided ? "-0.1" : std::to_string(clearance[i])) + "}");
  }
  const std::vector<BatchReplayLink> r = SelectRunsToReplay(lines, 5);
  ASSERT_EQ(r.size(), 7u);  // 2 collided + 5 of the 5 completed, non-collided others
  EXPECT_EQ(r[0].index, 2);
  EXPECT_EQ(r[1].index, 6);
  EXPECT_EQ(r[0].reason, "collided");
  // Lowest clearance first; run 7 (0.05) failed, so it is not among them.
  const long expected[] = {3, 1, 5, 4, 0};
  for (int k = 0; k < 5; ++k) EXPECT_EQ(r[2 + k].index, expected[k]) << k;
  EXPECT_EQ(SelectRunsToReplay(lines, 2).size(), 4u);
  const std::vector<BatchGroup> g = GroupRuns(lines);
  ASSERT_EQ(g.size(), 4u);  // (lidar|oracle) x (hua|none), sorted
  EXPECT_EQ(g[0].perception, "lidar");
  EXPECT_EQ(g[0].law, "hua");
  EXPECT_EQ(g[0].runs, 2);      // runs 0, 2
  EXPECT_EQ(g[0].collisions, 1);
  EXPECT_DOUBLE_EQ(g[0].rate, 0.5);
  // Wilson, 1 of 2 at z = 1.96: centre 0.5, half = z sqrt(0.5 + z^2/4) / (2 + z^2).
  const double z = 1.959963984540054;
  EXPECT_NEAR(g[0].upper, 0.5 + z * std::sqrt(0.5 + z * z / 4) / (2 + z * z), 1e-12);
  EXPECT_EQ(g[3].perception, "oracle");
  EXPECT_EQ(g[3].law, "none");
  EXPECT_EQ(g[3].failures, 1);  // run 7
  EXPECT_THROW(SelectRunsToReplay({"{\"law\":\"hua\"}"}), std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
