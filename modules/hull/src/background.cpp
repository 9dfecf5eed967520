#include "topopose/hull/background.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace topopose::hull {

namespace {
cv::Mat toBgrFloat(const cv::Mat& in) {
  cv::Mat img = in;
  if (img.channels() == 1) cv::cvtColor(img, img, cv::COLOR_GRAY2BGR);
  else if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2BGR);
  cv::Mat f;
  img.convertTo(f, CV_32FC3);
  return f;
}

cv::Mat disk(int r) {
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
}
}  // namespace

void BackgroundSegmenter::setBackground(const std::vector<cv::Mat>& frames) {
  if (frames.empty()) throw std::invalid_argument("BackgroundSegmenter: no background frame");
  const cv::Size size = frames.front().size();
  cv::Mat sum = cv::Mat::zeros(size, CV_32FC3), sum2 = cv::Mat::zeros(size, CV_32FC1);
  std::vector<cv::Mat> fs;
  for (const cv::Mat& f : frames) {
    if (f.size() != size) throw std::invalid_argument("BackgroundSegmenter: frame sizes differ");
    fs.push_back(toBgrFloat(f));
    sum += fs.back();
  }
  mean_ = sum / static_cast<double>(fs.size());
  for (const cv::Mat& f : fs) {
    cv::Mat d = f - mean_, d2;
    cv::multiply(d, d, d2);
    std::vector<cv::Mat> ch;
    cv::split(d2, ch);
    sum2 += ch[0] + ch[1] + ch[2];
  }
  cv::sqrt(sum2 / static_cast<double>(fs.size()), sigma_);
  // A single image (or a very still video) gives no spread: camera noise of
  // a few gray levels is assumed, and the spread is smoothed spatially.
  cv::GaussianBlur(sigma_, sigma_, cv::Size(5, 5), 0);
  cv::max(sigma_, 3.0, sigma_);
}

cv::Mat BackgroundSegmenter::segment(const cv::Mat& image) const {
  if (mean_.empty()) throw std::logic_error("BackgroundSegmenter: no background set");
  if (image.size() != mean_.size())
    throw std::invalid_argument("BackgroundSegmenter: image and background sizes differ");
  const cv::Mat img = toBgrFloat(image);
  cv::Mat mask(img.size(), CV_8U, cv::Scalar(0));
  const SegmentationOptions& o = options_;
  for (int r = 0; r < img.rows; ++r) {
    const cv::Vec3f* I = img.ptr<cv::Vec3f>(r);
    const cv::Vec3f* E = mean_.ptr<cv::Vec3f>(r);
    const float* S = sigma_.ptr<float>(r);
    std::uint8_t* m = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < img.cols; ++c) {
      const cv::Vec3f d = I[c] - E[c];
      const double diff = std::sqrt(d.dot(d));
      if (diff <= std::max(o.min_difference, o.noise_sigmas * S[c])) continue;
      // Brightness distortion alpha (I ~ alpha E) and chromaticity distortion.
      const double ee = E[c].dot(E[c]);
      const double alpha = ee > 1.0 ? I[c].dot(E[c]) / ee : 10.0;
      const cv::Vec3f chroma = I[c] - static_cast<float>(alpha) * E[c];
      const double cd = std::sqrt(chroma.dot(chroma));
      const bool same_colour = cd <= std::max(o.min_difference, o.chroma_sigmas * S[c]);
      const bool shadow = same_colour && alpha >= o.shadow_min && alpha < 1.0;
      const bool highlight = same_colour && alpha >= 1.0 && alpha <= o.highlight_max;
      if (!shadow && !highlight) m[c] = 255;
    }
  }
  if (o.open_radius > 0) cv::morphologyEx(mask, mask, cv::MORPH_OPEN, disk(o.open_radius));
  if (o.close_radius > 0) cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, disk(o.close_radius));
  if (o.largest_blob) {
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    int best = 0, best_area = 0;
    for (int l = 1; l < n; ++l)
      if (stats.at<int>(l, cv::CC_STAT_AREA) > best_area) {
        best_area = stats.at<int>(l, cv::CC_STAT_AREA);
        best = l;
      }
    mask = best > 0 ? (labels == best) : cv::Mat::zeros(mask.size(), CV_8U);
    if (best > 0 && o.max_hole_fraction > 0) {
      // Holes: background components (4-connected) that do not touch the border.
      cv::Mat inv = 255 - mask, hl, hs, hc;
      const int nh = cv::connectedComponentsWithStats(inv, hl, hs, hc, 4, CV_32S);
      for (int l = 1; l < nh; ++l) {
        const int x = hs.at<int>(l, cv::CC_STAT_LEFT), y = hs.at<int>(l, cv::CC_STAT_TOP);
        const int w = hs.at<int>(l, cv::CC_STAT_WIDTH), h = hs.at<int>(l, cv::CC_STAT_HEIGHT);
        const bool border = x == 0 || y == 0 || x + w == mask.cols || y + h == mask.rows;
        if (!border && hs.at<int>(l, cv::CC_STAT_AREA) <= o.max_hole_fraction * best_area)
          mask.setTo(255, hl == l);
      }
    }
  }
  return mask;
}

}  // namespace topopose::hull
