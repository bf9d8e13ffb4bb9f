#include "vo/soak.hpp"

#include <gtest/gtest.h>

namespace mcvo::vo {
namespace {

TEST(Soak, GrowthIsTheLeastSquaresSlopeAfterTheWarmup) {
  std::vector<SoakRow> rows(4);
  const double t[] = {5, 10, 40, 70}, rss[] = {50, 60, 61, 62};  // on a line after 10 s: +2 MiB per minute
  for (int i = 0; i < 4; ++i) {
    rows[i].t_s = t[i];
    rows[i].rss_mib = rss[i];
  }
  EXPECT_DOUBLE_EQ(rss_growth_mib_per_min(rows, 10.0), 2.0);
  // All four rows: mean t 31.25 s, mean RSS 58.25 MiB; sum dt dr = 348.75, sum dt^2 = 2718.75.
  EXPECT_NEAR(rss_growth_mib_per_min(rows, 0.0), 60.0 * 348.75 / 2718.75, 1e-12);
  EXPECT_EQ(rss_growth_mib_per_min(rows, 100.0), 0.0);  // no row after the warm-up
  EXPECT_EQ(rss_growth_mib_per_min({}, 0.0), 0.0);
}

TEST(Soak, RowsEveryKFramesAndAtTheLastOne) {
  SoakOptions so;
  so.frames = 25;
  so.every = 10;
  so.width = 160;
  so.height = 120;
  int seen = 0;
  const auto rows = run_soak(so, VoOptions{}, [&](const SoakRow&) { ++seen; });
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(seen, 3);
  EXPECT_EQ(rows[0].frame, 10);
  EXPECT_EQ(rows[1].frame, 20);
  EXPECT_EQ(rows[2].frame, 25);
  EXPECT_DOUBLE_EQ(rows[2].t_s, 25 / 20.0);
  EXPECT_GT(rows[2].rss_mib, 0.0);
  EXPECT_GE(rows[2].peak_rss_mib, rows[2].rss_mib);
  EXPECT_EQ(rows[2].lost_frames, 0);  // the synthetic box tracks from the first frame
  EXPECT_GE(rows[2].keyframes, 1);
}

TEST(Soak, BadOptionsNameTheField) {
  SoakOptions so;
  so.every = 0;
  EXPECT_NE(so.check().find("every"), std::string::npos);
  EXPECT_THROW(run_soak(so, VoOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace mcvo::vo
