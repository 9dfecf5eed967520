// A tiny visual-hull carver for the tests, written from FORMATS.md section 1
// only (it reads rig.yaml with cv::FileStorage and projects voxel centres by
// itself), so that it checks the capture files independently of our readers.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace carve {

// A truth file read with plain JSON, not with topopose's reader.
inline std::map<std::string, cv::Vec3d> readTruth(const std::string& file) {
  std::ifstream in(file);
  const nlohmann::json j = nlohmann::json::parse(in);
  std::map<std::string, cv::Vec3d> out;
  for (auto it = j.at("parts").begin(); it != j.at("parts").end(); ++it)
    out[it.key()] = cv::Vec3d(it.value()[0].get<double>(), it.value()[1].get<double>(),
                              it.value()[2].get<double>());
  return out;
}

struct Cam {
  cv::Matx33d K, R;
  cv::Vec3d t;
  int w = 0, h = 0;
  std::string pattern;
  cv::Mat sil;  // the frame being carved
};

struct Hull {
  std::array<int, 3> dims{};
  cv::Vec3d min;     // minimum corner of the grid
  double vs = 0;     // voxel size
  std::vector<unsigned char> occ;
  bool at(int x, int y, int z) const {
    if (x < 0 || y < 0 || z < 0 || x >= dims[0] || y >= dims[1] || z >= dims[2]) return false;
    return occ[static_cast<std::size_t>(x + dims[0] * (y + dims[1] * z))] != 0;
  }
  cv::Vec3d centre(int x, int y, int z) const {
    return {min[0] + (x + 0.5) * vs, min[1] + (y + 0.5) * vs, min[2] + (z + 0.5) * vs};
  }
  // Occupied voxel at the voxel of p or one of its 26 neighbours.
  bool nearOccupied(const cv::Vec3d& p) const {
    const int x = static_cast<int>(std::floor((p[0] - min[0]) / vs));
    const int y = static_cast<int>(std::floor((p[1] - min[1]) / vs));
    const int z = static_cast<int>(std::floor((p[2] - min[2]) / vs));
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (at(x + dx, y + dy, z + dz)) return true;
    return false;
  }
  std::size_t count() const {
    std::size_t n = 0;
    for (unsigned char c : occ) n += c != 0;
    return n;
  }
  bool touchesBorder() const {
    for (int z = 0; z < dims[2]; ++z)
      for (int y = 0; y < dims[1]; ++y)
        for (int x = 0; x < dims[0]; ++x)
          if (at(x, y, z) && (x == 0 || y == 0 || z == 0 || x == dims[0] - 1 ||
                              y == dims[1] - 1 || z == dims[2] - 1))
            return true;
    return false;
  }
};

struct Capture {
  cv::Vec3d vmin, vmax;
  int threshold = 127;
  std::vector<Cam> cams;
  std::string dir;
};

inline cv::Matx33d mat3(const cv::FileNode& n) {
  cv::Mat m;
  n >> m;
  m.convertTo(m, CV_64F);
  return cv::Matx33d(m.ptr<double>());
}

inline Capture readCapture(const std::string& dir) {
  Capture c;
  c.dir = dir;
  cv::FileStorage fs(dir + "/rig.yaml", cv::FileStorage::READ);
  if (!fs.isOpened()) return c;
  for (int i = 0; i < 3; ++i) {
    c.vmin[i] = static_cast<double>(fs["volume"]["min"][i]);
    c.vmax[i] = static_cast<double>(fs["volume"]["max"][i]);
  }
  if (!fs["silhouette_threshold"].empty()) c.threshold = static_cast<int>(fs["silhouette_threshold"]);
  for (const auto& n : fs["cameras"]) {
    Cam cam;
    cam.w = static_cast<int>(n["image_size"][0]);
    cam.h = static_cast<int>(n["image_size"][1]);
    cam.K = mat3(n["K"]);
    cam.R = mat3(n["R"]);
    cv::Mat t;
    n["t"] >> t;
    t.convertTo(t, CV_64F);
    cam.t = cv::Vec3d(t.ptr<double>());
    cam.pattern = static_cast<std::string>(n["silhouettes"]);
    c.cams.push_back(cam);
  }
  return c;
}

// Carves frame `frame` at n voxels along the longest side of the volume.
inline Hull carveFrame(Capture& c, int frame, int n) {
  for (Cam& cam : c.cams) {
    char name[512];
    std::snprintf(name, sizeof name, cam.pattern.c_str(), frame);
    cam.sil = cv::imread(c.dir + "/" + name, cv::IMREAD_GRAYSCALE);
  }
  Hull h;
  const cv::Vec3d size = c.vmax - c.vmin;
  h.vs = std::max(size[0], std::max(size[1], size[2])) / n;
  for (int i = 0; i < 3; ++i) h.dims[static_cast<std::size_t>(i)] = static_cast<int>(std::ceil(size[i] / h.vs - 1e-9));
  h.min = c.vmin;
  h.occ.assign(static_cast<std::size_t>(h.dims[0]) * h.dims[1] * h.dims[2], 0);
  for (int z = 0; z < h.dims[2]; ++z)
    for (int y = 0; y < h.dims[1]; ++y)
      for (int x = 0; x < h.dims[0]; ++x) {
        const cv::Vec3d X = h.centre(x, y, z);
        bool in = true;
        for (const Cam& cam : c.cams) {
          if (cam.sil.empty()) return h;  // a missing image: nothing carved
          const cv::Vec3d xc = cam.R * X + cam.t;
          if (xc[2] <= 0) { in = false; break; }
          const cv::Vec3d p = cam.K * xc;
          const double u = p[0] / p[2], v = p[1] / p[2];
          const int iu = static_cast<int>(std::floor(u + 0.5)), iv = static_cast<int>(std::floor(v + 0.5));
          if (iu < 0 || iv < 0 || iu >= cam.w || iv >= cam.h ||
              cam.sil.at<unsigned char>(iv, iu) <= c.threshold) {
            in = false;
            break;
          }
        }
        h.occ[static_cast<std::size_t>(x + h.dims[0] * (y + h.dims[1] * z))] = in ? 1 : 0;
      }
  return h;
}

// 26-connected components of the occupied voxels for which keep() is
// true: a label per voxel (-1: none) and the size of each component.
struct Components {
  std::vector<int> label;
  std::vector<int> sizes;
  // The label of a kept voxel at p's voxel or one of its 26 neighbours (-1: none).
  int near(const Hull& h, const cv::Vec3d& p) const {
    const int x = static_cast<int>(std::floor((p[0] - h.min[0]) / h.vs));
    const int y = static_cast<int>(std::floor((p[1] - h.min[1]) / h.vs));
    const int z = static_cast<int>(std::floor((p[2] - h.min[2]) / h.vs));
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (h.at(x + dx, y + dy, z + dz)) {
            const int l = label[static_cast<std::size_t>(x + dx + h.dims[0] * (y + dy + h.dims[1] * (z + dz)))];
            if (l >= 0) return l;
          }
    return -1;
  }
};

template <class Keep>
Components components(const Hull& h, Keep keep) {
  Components out;
  std::vector<int>& sizes = out.sizes;
  std::vector<int>& label = out.label;
  label.assign(h.occ.size(), -1);
  int count = 0;
  std::vector<std::array<int, 3>> stack;
  for (int z = 0; z < h.dims[2]; ++z)
    for (int y = 0; y < h.dims[1]; ++y)
      for (int x = 0; x < h.dims[0]; ++x) {
        const std::size_t i = static_cast<std::size_t>(x + h.dims[0] * (y + h.dims[1] * z));
        if (!h.occ[i] || label[i] >= 0 || !keep(h.centre(x, y, z))) continue;
        label[i] = count;
        sizes.push_back(0);
        stack.push_back({x, y, z});
        while (!stack.empty()) {
          const auto q = stack.back();
          stack.pop_back();
          ++sizes.back();
          for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                const int a = q[0] + dx, b = q[1] + dy, cc = q[2] + dz;
                if (!h.at(a, b, cc)) continue;
                const std::size_t j = static_cast<std::size_t>(a + h.dims[0] * (b + h.dims[1] * cc));
                if (label[j] >= 0 || !keep(h.centre(a, b, cc))) continue;
                label[j] = count;
                stack.push_back({a, b, cc});
              }
        }
        ++count;
      }
  return out;
}

// Euler characteristic of the union of the closed unit cubes of the occupied
// voxels (26-connected object): components - tunnels + cavities.
inline long euler(const Hull& h) {
  const int X = h.dims[0] + 1, Y = h.dims[1] + 1, Z = h.dims[2] + 1;
  const std::size_t n = static_cast<std::size_t>(X) * Y * Z;
  // Cells of the lattice by their lower corner: vertex, 3 edges, 3 faces.
  std::vector<unsigned char> vert(n, 0), edge(3 * n, 0), face(3 * n, 0);
  auto id = [&](int x, int y, int z) { return static_cast<std::size_t>(x + X * (y + Y * z)); };
  long cubes = 0;
  for (int z = 0; z < h.dims[2]; ++z)
    for (int y = 0; y < h.dims[1]; ++y)
      for (int x = 0; x < h.dims[0]; ++x) {
        if (!h.at(x, y, z)) continue;
        ++cubes;
        for (int c = 0; c < 8; ++c) vert[id(x + (c & 1), y + ((c >> 1) & 1), z + (c >> 2))] = 1;
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b) {
            edge[3 * id(x, y + a, z + b) + 0] = 1;  // along x
            edge[3 * id(x + a, y, z + b) + 1] = 1;  // along y
            edge[3 * id(x + a, y + b, z) + 2] = 1;  // along z
          }
        for (int a = 0; a < 2; ++a) {
          face[3 * id(x + a, y, z) + 0] = 1;  // normal x
          face[3 * id(x, y + a, z) + 1] = 1;  // normal y
          face[3 * id(x, y, z + a) + 2] = 1;  // normal z
        }
      }
  long V = 0, E = 0, F = 0;
  for (unsigned char v : vert) V += v;
  for (unsigned char e : edge) E += e;
  for (unsigned char f : face) F += f;
  return V - E + F - cubes;
}

}  // namespace carve
