#include "topopose/io/image_io.h"

#include "topopose/common/error.h"
#include "topopose/io/size_checks.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>

namespace topopose::io {

namespace {

// The size a camera declares, checked against the image's header before
// anything is decoded: OpenCV decodes a whole image before its size can be
// refused, and a small compressed file can decode to gigabytes.
void checkHeaderSize(const std::string& path, int width, int height, const std::string& who) {
  if (width <= 0 || height <= 0) return;
  const std::optional<ImageSize> size = probeImageSize(path);
  if (!size)
    throw InputError(path + ": not an image format whose size topopose reads from the header "
                     "before decoding (PNG, JPEG, BMP, PNM, TIFF, WebP, Sun raster or Radiance HDR; "
                     "convert it to PNG) (" + who + ")");
  if (size->width != width || size->height != height)
    throw InputError(path + ": image is " + std::to_string(size->width) + "x" +
                     std::to_string(size->height) + " (from its header) but " + who +
                     " declares image_size [" + std::to_string(width) + ", " +
                     std::to_string(height) + "]");
}

cv::Mat readAny(const std::string& path, int flags, const std::string& who, int width, int height) {
  if (!std::filesystem::exists(path))
    throw InputError(path + ": no such image (" + who + ")");
  checkHeaderSize(path, width, height, who);
  cv::Mat img;
  try {
    img = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot read the image (" + e.err + ")");
  }
  if (img.empty()) throw InputError(path + ": not an image OpenCV can read (" + who + ")");
  return img;
}

void checkSize(const cv::Mat& img, const std::string& path, int width, int height,
               const std::string& who) {
  if (width > 0 && height > 0 && (img.cols != width || img.rows != height))
    throw InputError(path + ": image is " + std::to_string(img.cols) + "x" +
                     std::to_string(img.rows) + " but " + who + " declares image_size [" +
                     std::to_string(width) + ", " + std::to_string(height) + "]");
}

cv::Mat toBgr8(const cv::Mat& in) {
  cv::Mat img = in;
  if (img.depth() != CV_8U) {
    img.convertTo(img, CV_8U, img.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
  }
  if (img.channels() == 1) cv::cvtColor(img, img, cv::COLOR_GRAY2BGR);
  else if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2BGR);
  return img;
}

}  // namespace

cv::Mat readGrayImage(const std::string& path, int width, int height, const std::string& who) {
  cv::Mat img = readAny(path, cv::IMREAD_GRAYSCALE, who, width, height);
  checkSize(img, path, width, height, who);
  return img;
}

cv::Mat readColorImage(const std::string& path, int width, int height, const std::string& who) {
  cv::Mat img = readAny(path, cv::IMREAD_COLOR, who, width, height);
  checkSize(img, path, width, height, who);
  return img;
}

cv::Mat readDepthImage(const std::string& path, int width, int height, const std::string& who) {
  cv::Mat img = readAny(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR, who, width, height);
  if (img.channels() != 1 || img.depth() != CV_16U)
    throw InputError(path + ": expected a 16-bit single-channel depth image (" + who + ")");
  checkSize(img, path, width, height, who);
  return img;
}

std::vector<cv::Mat> readBackgroundFrames(const std::string& path, int width, int height,
                                          const std::string& who, int max_frames) {
  if (!std::filesystem::exists(path))
    throw InputError(path + ": no such background image or video (" + who + ")");
  // An image first; anything else is tried as a video.
  cv::Mat img;
  try {
    if (cv::haveImageReader(path)) {
      checkHeaderSize(path, width, height, who);
      img = cv::imread(path, cv::IMREAD_COLOR);
    }
  } catch (const cv::Exception&) {
    img.release();
  }
  if (!img.empty()) {
    checkSize(img, path, width, height, who);
    return {img};
  }
  std::vector<cv::Mat> frames;
  try {
    cv::VideoCapture cap(path);
    if (!cap.isOpened())
      throw InputError(path + ": neither an image nor a video OpenCV can read (" + who + ")");
    // The container's frame size, before any frame is decoded.
    const int cw = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH));
    const int ch = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT));
    if (width > 0 && height > 0 && cw > 0 && ch > 0 && (cw != width || ch != height))
      throw InputError(path + ": video frames are " + std::to_string(cw) + "x" + std::to_string(ch) +
                       " but " + who + " declares image_size [" + std::to_string(width) + ", " +
                       std::to_string(height) + "]");
    std::vector<cv::Mat> all;
    cv::Mat f;
    while (cap.read(f) && all.size() < 2000) {
      if (all.empty()) checkSize(f, path, width, height, who);
      all.push_back(toBgr8(f).clone());
    }
    if (all.empty()) throw InputError(path + ": the background video has no frame (" + who + ")");
    const std::size_t n = std::min<std::size_t>(all.size(), static_cast<std::size_t>(
                                                              std::max(1, max_frames)));
    for (std::size_t i = 0; i < n; ++i) frames.push_back(all[i * all.size() / n]);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot read the background video (" + e.err + ")");
  }
  checkSize(frames.front(), path, width, height, who);
  return frames;
}

}  // namespace topopose::io
