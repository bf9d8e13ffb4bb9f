#include "experiments/runner/report.hpp"

#include <cstdlib>
#include <fstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/test_support.hpp"

namespace fs = std::filesystem;
using mcvo::test::read_text;
using mcvo::test::TempDir;

namespace mcvo::runner {
namespace {

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

Report fixture() {
  Report r;
  r.title = "T <1>";
  r.intro = {"made by `mcvo sweep`"};
  ReportSection s;
  s.title = "Results";
  Table t;
  t.header = {"lighting", "success"};
  t.rows = {{"day", "1"}, {"a|b", "0.5"}};
  s.tables = {t, t};
  s.table_captions = {"first", ""};
  s.images = {{"plots/success_rate.png", "success vs cameras"}};
  r.sections.push_back(s);
  ReportSection f;
  f.title = "Frames";
  f.image_grid = true;
  f.images = {{"frames/a.png", "a"}, {"frames/b.png", "b"}};
  r.sections.push_back(f);
  return r;
}

TEST(Report, MarkdownHasEveryTableRowAndImage) {
  const std::string md = render_markdown(fixture());
  EXPECT_EQ(md.rfind("# T <1>\n", 0), 0u);
  EXPECT_EQ(count(md, "| lighting | success |"), 2u);
  EXPECT_NE(md.find("| a\\|b | 0.5 |"), std::string::npos);  // pipes in cells escaped
  EXPECT_NE(md.find("|---|---:|"), std::string::npos);
  EXPECT_NE(md.find("![success vs cameras](plots/success_rate.png)"), std::string::npos);
  EXPECT_NE(md.find("![a](frames/a.png)"), std::string::npos);
  EXPECT_NE(md.find("**first**"), std::string::npos);
}

TEST(Report, HtmlEscapesAndDeclaresWhatTheCheckExpects) {
  const Report r = fixture();
  const std::string html = render_html(r);
  EXPECT_NE(html.find("<title>T &lt;1&gt;</title>"), std::string::npos);
  EXPECT_EQ(count(html, "<table>"), 2u);
  EXPECT_EQ(r.num_tables(), 2);
  EXPECT_NE(html.find("data-expected-tables=\"2\""), std::string::npos);
  EXPECT_EQ(count(html, "<img "), 3u);
  EXPECT_NE(html.find("<code>mcvo sweep</code>"), std::string::npos);
  EXPECT_NE(html.find("<td>a|b</td>"), std::string::npos);
  EXPECT_NE(html.find("data-report-check"), std::string::npos);
}

TEST(Report, WriteReportPutsBothFilesInTheFolder) {
  TempDir tmp;
  write_report(fixture(), tmp.path() / "r");
  EXPECT_EQ(read_text(tmp.path() / "r" / "README.md"), render_markdown(fixture()));
  EXPECT_EQ(read_text(tmp.path() / "r" / "index.html"), render_html(fixture()));
}

TEST(Report, ThumbnailIsEightBitAndAtMostTheGivenWidth) {
  TempDir tmp;
  cv::Mat big(480, 640, CV_16UC1, cv::Scalar(257 * 100));
  ASSERT_TRUE(cv::imwrite((tmp.path() / "big.png").string(), big));
  ASSERT_TRUE(write_thumbnail(tmp.path() / "big.png", tmp.path() / "out" / "t.png", 320));
  const cv::Mat t = cv::imread((tmp.path() / "out" / "t.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(t.cols, 320);
  EXPECT_EQ(t.rows, 240);
  EXPECT_EQ(t.depth(), CV_8U);
  EXPECT_EQ(t.at<uint8_t>(120, 160), 100);  // 16-bit 100*257 maps to 8-bit 100
  EXPECT_FALSE(write_thumbnail(tmp.path() / "missing.png", tmp.path() / "x.png", 320));
}

TEST(Report, SelectColumnsKeepsOrderAndLabels) {
  Table t;
  t.header = {"a", "b", "c"};
  t.rows = {{"1", "2", "3"}};
  const Table s = select_columns(t, {"c", "a", "zz"}, {"C", "A", "Z"});
  EXPECT_EQ(s.header, (std::vector<std::string>{"C", "A", "Z"}));
  EXPECT_EQ(s.rows.at(0), (std::vector<std::string>{"3", "1", ""}));
}

// A one-seed sweep has no interval anywhere (every _ci95 cell empty): the plots are still drawn
// (matplotlib's errorbar raised StopIteration on all-NaN half-widths and the sweep lost its plots).
TEST(PlotSweep, OneSeedTableWithoutIntervalsIsPlotted) {
  TempDir tmp;
  {
    std::ofstream csv(tmp.path() / "aggregate.csv");
    csv << "lighting,num_cameras,success_rate,success_rate_ci95,success_rate_n\n"
        << "day,2,1,,1\nday,4,1,,1\nnir,2,1,,1\nnir,4,0.9958,,1\n";
  }
  const fs::path script = test::source_dir() / "experiments/report/plot_sweep.py";
  const std::string cmd = "/usr/bin/python3 '" + script.string() + "' --csv '" + (tmp.path() / "aggregate.csv").string() +
                          "' --x num_cameras --group lighting --metrics success_rate --out '" +
                          (tmp.path() / "plots").string() + "' > '" + (tmp.path() / "log.txt").string() + "' 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_TRUE(fs::exists(tmp.path() / "plots" / "success_rate.png"));
}

}  // namespace
}  // namespace mcvo::runner
