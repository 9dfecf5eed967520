#include "topopose/synth/depth_sensor.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace topopose::synth {

cv::Mat applyDepthSensor(const cv::Mat& exact, double scale, const DepthSensorModel& m,
                         unsigned seed) {
  if (exact.type() != CV_16U) throw std::invalid_argument("applyDepthSensor: expected CV_16U");
  cv::Mat out = exact.clone();
  if (m.exact()) return out;
  std::mt19937 rng(seed * 2654435761u + 12345u);
  const int rows = exact.rows, cols = exact.cols;
  auto metres = [&](int v, int u) { return exact.at<unsigned short>(v, u) * scale; };

  // Edges first, on the exact image: the sensor loses the pixels where the
  // surface turns away or ends.
  std::vector<char> drop(static_cast<std::size_t>(rows) * cols, 0);
  if (m.drop_edges)
    for (int v = 0; v < rows; ++v)
      for (int u = 0; u < cols; ++u) {
        const double z = metres(v, u);
        if (!(z > 0)) continue;
        const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
        for (int k = 0; k < 4; ++k) {
          const int uu = u + du[k], vv = v + dv[k];
          if (uu < 0 || vv < 0 || uu >= cols || vv >= rows) continue;
          const double w = metres(vv, uu);
          if (!(w > 0) || std::abs(w - z) > 0.02 + 0.03 * z) {
            drop[static_cast<std::size_t>(v) * cols + u] = 1;
            break;
          }
        }
      }
  if (m.holes > 0) {
    std::vector<int> measured;
    for (int i = 0; i < rows * cols; ++i)
      if (exact.at<unsigned short>(i / cols, i % cols) > 0) measured.push_back(i);
    if (!measured.empty()) {
      std::uniform_int_distribution<std::size_t> pick(0, measured.size() - 1);
      std::uniform_int_distribution<int> radius(1, 3);
      double lost = 0;
      const double target = m.holes * static_cast<double>(measured.size());
      while (lost < target) {
        const int c = measured[pick(rng)], r = radius(rng);
        const int cu = c % cols, cv0 = c / cols;
        for (int v = std::max(0, cv0 - r); v <= std::min(rows - 1, cv0 + r); ++v)
          for (int u = std::max(0, cu - r); u <= std::min(cols - 1, cu + r); ++u)
            if ((u - cu) * (u - cu) + (v - cv0) * (v - cv0) <= r * r) {
              char& d = drop[static_cast<std::size_t>(v) * cols + u];
              if (!d && exact.at<unsigned short>(v, u) > 0) lost += 1;
              d = 1;
            }
      }
    }
  }
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      unsigned short& o = out.at<unsigned short>(v, u);
      if (!o) continue;
      if (drop[static_cast<std::size_t>(v) * cols + u]) {
        o = 0;
        continue;
      }
      double z = metres(v, u);
      const double z2 = z * z;
      if (m.noise > 0) z += m.noise * z2 * gauss(rng);
      // Steps of disparity (inverse depth): levels step * z^2 apart.
      if (m.step > 0 && z > 0) z = 1.0 / (std::round(1.0 / (m.step * z)) * m.step);
      o = static_cast<unsigned short>(std::clamp(std::round(z / scale), 1.0, 65535.0));
    }
  return out;
}

}  // namespace topopose::synth
