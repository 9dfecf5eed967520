#include "topopose/render/timeline.h"

#include "topopose/common/error.h"
#include "topopose/common/atomic_file.h"
#include "topopose/render/snapshot.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

namespace topopose::render {

namespace {

constexpr int kMargin = 70;  // left and right of the chart (room for the axis labels)
const cv::Scalar kInk(40, 35, 30);
const cv::Scalar kGrid(225, 222, 218);
const cv::Scalar kBackground(246, 247, 248);

cv::Scalar bgr(const Eigen::Vector3d& rgb) {
  return cv::Scalar(255 * rgb.z(), 255 * rgb.y(), 255 * rgb.x());
}

void text(cv::Mat& img, const std::string& s, int x, int y, double scale = 0.5,
          const cv::Scalar& colour = kInk) {
  cv::putText(img, s, cv::Point(x, y), cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace

int TimelineLayout::xOf(int frame) const {
  const int span = std::max(1, last_frame - first_frame + 1);
  const double cell = static_cast<double>(right - left) / span;
  return left + static_cast<int>(std::lround((frame - first_frame + 0.5) * cell));
}

Eigen::Vector3i statusColourBgr(const FrameResult& r) {
  if (r.matched) return {80, 170, 60};   // green
  if (r.partial) return {40, 170, 240};  // amber
  return {70, 70, 200};                  // red
}

TimelineLayout timelineLayout(const std::vector<FrameResult>& results, const TimelineOptions& o) {
  TimelineLayout l;
  l.left = kMargin;
  l.right = o.width - kMargin;
  l.strip_top = 44;
  l.strip_bottom = 62;
  l.chart_top = 84;
  l.chart_bottom = o.height - 80;
  if (!results.empty()) {
    l.first_frame = results.front().frame;
    l.last_frame = results.back().frame;
    for (const FrameResult& r : results) {
      l.first_frame = std::min(l.first_frame, r.frame);
      l.last_frame = std::max(l.last_frame, r.frame);
    }
  }
  return l;
}

void renderTimeline(std::vector<FrameResult> results, const Eigen::Vector3d& up,
                    const TimelineOptions& o, const std::string& png) {
  if (results.empty()) throw InputError(png + ": no result to draw");
  if (o.width < 400 || o.height < 300)
    throw InputError(png + ": a timeline needs at least 400x300 pixels, got " +
                     std::to_string(o.width) + "x" + std::to_string(o.height));
  std::sort(results.begin(), results.end(),
            [](const FrameResult& a, const FrameResult& b) { return a.frame < b.frame; });
  const TimelineLayout l = timelineLayout(results, o);
  const Eigen::Vector3d u = up.norm() > 0 ? up.normalized() : Eigen::Vector3d::UnitZ();

  // The parts drawn, and the range of their heights.
  std::vector<std::string> parts = o.parts;
  if (parts.empty()) {
    std::set<std::string> seen;
    for (const FrameResult& r : results)
      for (const LabelledPart& p : r.parts)
        if (seen.insert(p.name).second) parts.push_back(p.name);
    std::sort(parts.begin(), parts.end());
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const FrameResult& r : results)
    for (const LabelledPart& p : r.parts)
      if (std::find(parts.begin(), parts.end(), p.name) != parts.end()) {
        lo = std::min(lo, p.position.dot(u));
        hi = std::max(hi, p.position.dot(u));
      }
  if (!(hi >= lo)) lo = 0, hi = 1;  // nothing labelled
  if (hi - lo < 1e-9) lo -= 0.5, hi += 0.5;
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
  auto yOf = [&](double h) {
    return l.chart_bottom - static_cast<int>(std::lround((h - lo) / (hi - lo) * (l.chart_bottom - l.chart_top)));
  };

  cv::Mat img(o.height, o.width, CV_8UC3, kBackground);
  int matched = 0, partial = 0, aborted = 0;
  for (const FrameResult& r : results) (r.matched ? matched : r.partial ? partial : aborted)++;
  const std::string title =
      !o.title.empty() ? o.title
                       : std::to_string(results.size()) + " frames: " + std::to_string(matched) +
                             " matched, " + std::to_string(partial) + " partial, " +
                             std::to_string(aborted) + " aborted";
  text(img, title, l.left, 28, 0.65);

  // Status strip: one cell per frame number (frames without a result stay blank).
  const int span = l.last_frame - l.first_frame + 1;
  const double cell = static_cast<double>(l.right - l.left) / span;
  for (const FrameResult& r : results) {
    const int x0 = l.left + static_cast<int>(std::floor((r.frame - l.first_frame) * cell));
    const int x1 = std::max(x0 + 1, l.left + static_cast<int>(std::floor((r.frame - l.first_frame + 1) * cell)));
    const Eigen::Vector3i c = statusColourBgr(r);
    cv::rectangle(img, cv::Point(x0, l.strip_top), cv::Point(x1 - 1, l.strip_bottom - 1),
                  cv::Scalar(c.x(), c.y(), c.z()), cv::FILLED);
  }
  text(img, "status", 8, l.strip_bottom - 4, 0.45);
  // The frames the sequence pass relabelled: a triangle under the strip.
  for (int f : o.changed_frames) {
    if (f < l.first_frame || f > l.last_frame) continue;
    const int x = l.xOf(f);
    const std::vector<cv::Point> tri{{x, l.strip_bottom + 2}, {x - 4, l.strip_bottom + 10},
                                     {x + 4, l.strip_bottom + 10}};
    cv::fillConvexPoly(img, tri, kInk, cv::LINE_AA);
  }

  // Chart: grid, heights, axes.
  for (int k = 0; k <= 4; ++k) {
    const double h = lo + (hi - lo) * k / 4.0;
    const int y = yOf(h);
    cv::line(img, cv::Point(l.left, y), cv::Point(l.right, y), kGrid, 1);
    text(img, fixed(h, 2), 8, y + 5, 0.42);
  }
  const int ticks = std::min(span, 10);
  for (int k = 0; k <= ticks; ++k) {
    const int f = l.first_frame + static_cast<int>(std::lround(static_cast<double>(span - 1) * k / std::max(1, ticks)));
    const int x = l.xOf(f);
    cv::line(img, cv::Point(x, l.chart_bottom), cv::Point(x, l.chart_bottom + 5), kInk, 1);
    text(img, std::to_string(f), x - 10, l.chart_bottom + 22, 0.42);
  }
  text(img, "frame", (l.left + l.right) / 2 - 20, l.chart_bottom + 44, 0.45);
  text(img, "height", 8, l.chart_top - 8, 0.45);
  cv::rectangle(img, cv::Point(l.left, l.chart_top), cv::Point(l.right, l.chart_bottom), kInk, 1);
  for (const std::string& name : parts) {
    const cv::Scalar colour = bgr(partColour(name));
    std::optional<cv::Point> last;
    int last_frame = 0;
    for (const FrameResult& r : results) {
      const auto it = std::find_if(r.parts.begin(), r.parts.end(),
                                   [&](const LabelledPart& p) { return p.name == name; });
      if (it == r.parts.end()) {
        last.reset();  // a missing part breaks its line
        continue;
      }
      const cv::Point pt(l.xOf(r.frame), yOf(it->position.dot(u)));
      if (last && r.frame == last_frame + 1) cv::line(img, *last, pt, colour, 2, cv::LINE_AA);
      cv::circle(img, pt, 2, colour, cv::FILLED, cv::LINE_AA);
      last = pt;
      last_frame = r.frame;
    }
  }
  // Legend.
  int x = l.left;
  for (const std::string& name : parts) {
    cv::line(img, cv::Point(x, o.height - 16), cv::Point(x + 22, o.height - 16), bgr(partColour(name)), 3);
    text(img, name, x + 28, o.height - 11, 0.45);
    x += 40 + 9 * static_cast<int>(name.size());
  }
  const std::string note = "green matched, amber partial, red aborted; triangles: relabelled by the sequence pass";
  text(img, note, std::max(l.left, o.width - kMargin - 8 * static_cast<int>(note.size()) + 60), o.height - 11, 0.4);

  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", img, bytes)) throw InputError(png + ": cannot encode the PNG");
  writeFileAtomic(png, std::string(bytes.begin(), bytes.end()));
}

}  // namespace topopose::render
