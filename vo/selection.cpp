#include "vo/selection.hpp"

#include <algorithm>
#include <cmath>

#include "vo/photometric.hpp"

namespace mcvo::vo {

int selection_target(const SelectionOptions& o, int width, int height) {
  if (!o.scale_with_area) return o.points_per_camera;
  const double s = static_cast<double>(width) * height / (640.0 * 480.0);
  return std::max(10, static_cast<int>(std::lround(o.points_per_camera * s)));
}

cv::Mat adaptive_threshold_map(const cv::Mat& gn, const SelectionOptions& o) {
  const int b = o.block_size;
  const int bw = (gn.cols + b - 1) / b, bh = (gn.rows + b - 1) / b;
  cv::Mat med(bh, bw, CV_32F);
  std::vector<int> hist(256);
  for (int by = 0; by < bh; ++by)
    for (int bx = 0; bx < bw; ++bx) {
      std::fill(hist.begin(), hist.end(), 0);
      int n = 0;
      for (int y = by * b; y < std::min(gn.rows, (by + 1) * b); ++y) {
        const float* r = gn.ptr<float>(y);
        for (int x = bx * b; x < std::min(gn.cols, (bx + 1) * b); ++x, ++n)
          ++hist[std::min(255, static_cast<int>(r[x]))];
      }
      int acc = 0, m = 0;
      for (; m < 255; ++m) {
        acc += hist[m];
        if (2 * acc >= n) break;
      }
      med.at<float>(by, bx) = static_cast<float>(m) + 0.5f;
    }
  // 3x3 smoothing over blocks so the threshold does not jump at block borders.
  cv::Mat thr(bh, bw, CV_32F);
  for (int by = 0; by < bh; ++by)
    for (int bx = 0; bx < bw; ++bx) {
      float s = 0;
      int n = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int yy = by + dy, xx = bx + dx;
          if (yy < 0 || xx < 0 || yy >= bh || xx >= bw) continue;
          s += med.at<float>(yy, xx);
          ++n;
        }
      thr.at<float>(by, bx) = s / n + static_cast<float>(o.gradient_margin);
    }
  cv::Mat out(gn.rows, gn.cols, CV_32F);
  for (int y = 0; y < gn.rows; ++y) {
    float* r = out.ptr<float>(y);
    for (int x = 0; x < gn.cols; ++x) r[x] = thr.at<float>(y / b, x / b);
  }
  return out;
}

namespace {

struct Best {
  int x = -1, y = -1;
  float g = 0;
};

// Best pixel in a rectangle whose |grad| exceeds factor * threshold.
Best best_in(const cv::Mat& gn, const cv::Mat& thr, int x0, int y0, int x1, int y1, float factor) {
  Best b;
  for (int y = y0; y < y1; ++y) {
    const float* g = gn.ptr<float>(y);
    const float* t = thr.ptr<float>(y);
    for (int x = x0; x < x1; ++x)
      if (g[x] > factor * t[x] && g[x] > b.g) b = {x, y, g[x]};
  }
  return b;
}

// Recursive cells: a cell of level L found a point if any of its four children did; if none did,
// it takes its own best pixel above threshold * coarse_factor^L.
bool select_cell(const cv::Mat& gn, const cv::Mat& thr, int x0, int y0, int size, int level,
                 const SelectionOptions& o, int border, std::vector<Candidate>* out) {
  const int x1 = std::min(x0 + size, gn.cols - border), y1 = std::min(y0 + size, gn.rows - border);
  if (x0 >= x1 || y0 >= y1) return false;
  if (level == 0) {
    const Best b = best_in(gn, thr, x0, y0, x1, y1, 1.f);
    if (b.x < 0) return false;
    out->push_back({Vec2(b.x, b.y), 0, b.g});
    return true;
  }
  const int half = size / 2;
  bool any = false;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
      any |= select_cell(gn, thr, x0 + i * half, y0 + j * half, half, level - 1, o, border, out);
  if (any) return true;
  const Best b = best_in(gn, thr, x0, y0, x1, y1, static_cast<float>(std::pow(o.coarse_factor, level)));
  if (b.x < 0) return false;
  out->push_back({Vec2(b.x, b.y), level, b.g});
  return true;
}

std::vector<Candidate> select_with_cell(const cv::Mat& gn, const cv::Mat& thr, int cell,
                                        const SelectionOptions& o) {
  std::vector<Candidate> out;
  const int top = o.selection_levels - 1;
  const int big = cell << top;
  const int b = o.border;
  for (int y = b; y < gn.rows - b; y += big)
    for (int x = b; x < gn.cols - b; x += big) select_cell(gn, thr, x, y, big, top, o, b, &out);
  return out;
}

}  // namespace

std::vector<Candidate> select_candidates(const CameraPyramid& p, const SelectionOptions& o) {
  const cv::Mat& gx = p.grad_x[0];
  const cv::Mat& gy = p.grad_y[0];
  cv::Mat gn(gx.rows, gx.cols, CV_32F);
  for (int y = 0; y < gx.rows; ++y) {
    const float* a = gx.ptr<float>(y);
    const float* c = gy.ptr<float>(y);
    float* r = gn.ptr<float>(y);
    for (int x = 0; x < gx.cols; ++x) r[x] = std::sqrt(a[x] * a[x] + c[x] * c[x]);
  }
  // Clipped pixels: no candidate whose pattern (radius 2) touches one.
  const cv::Mat& im = p.image[0];
  for (int y = 0; y < im.rows; ++y) {
    const float* row = im.ptr<float>(y);
    for (int x = 0; x < im.cols; ++x) {
      if (!(row[x] > o.max_intensity)) continue;
      for (int yy = std::max(0, y - kPatternRadius); yy <= std::min(im.rows - 1, y + kPatternRadius); ++yy) {
        float* g = gn.ptr<float>(yy);
        for (int xx = std::max(0, x - kPatternRadius); xx <= std::min(im.cols - 1, x + kPatternRadius); ++xx) g[xx] = 0;
      }
    }
  }
  const cv::Mat thr = adaptive_threshold_map(gn, o);
  const int target = selection_target(o, gx.cols, gx.rows);
  double cell = std::sqrt(static_cast<double>(gx.cols) * gx.rows / target);
  std::vector<Candidate> best;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const int c = std::max(1, static_cast<int>(std::lround(cell)));
    std::vector<Candidate> got = select_with_cell(gn, thr, c, o);
    const double n = static_cast<double>(std::max<size_t>(got.size(), 1));
    if (best.empty() || std::abs(static_cast<int>(got.size()) - target) <
                            std::abs(static_cast<int>(best.size()) - target))
      best = std::move(got);
    if (std::abs(n - target) < 0.15 * target || c == 1) break;
    cell = std::max(1.0, cell * std::sqrt(n / target));
  }
  return best;
}

}  // namespace mcvo::vo
