// The parts of the render module that need no VTK: the colours, the views a
// --view names, a result's title and scene. Apart from snapshot.cpp so that a
// program using only these (the topopose tool, which draws in a plugin) does
// not link VTK's rendering.
#include "topopose/render/snapshot.h"

#include "topopose/common/error.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <map>
#include <sstream>

namespace topopose::render {

namespace {

using Colour = Eigen::Vector3d;

// Tableau 10 (Stone, Tableau Software), without its blue, which the tree uses.
const std::array<Colour, 8> kPalette = {{{0.84, 0.15, 0.16},
                                         {1.00, 0.50, 0.05},
                                         {0.17, 0.63, 0.17},
                                         {0.58, 0.40, 0.74},
                                         {0.09, 0.75, 0.81},
                                         {0.55, 0.34, 0.29},
                                         {0.89, 0.47, 0.76},
                                         {0.74, 0.74, 0.13}}};
enum PaletteIndex { kRed, kOrange, kGreen, kPurple, kCyan, kBrown, kPink, kOlive };

// Fixed colours for the built-in models' parts (FORMATS.md section 5), so
// that the parts of one model never share a colour.
const std::map<std::string, int>& builtinColours() {
  static const std::map<std::string, int> m = {
      {"head", kRed},        {"neck", kBrown},     {"pelvis", kPink},   {"hand_l", kOrange},
      {"hand_r", kGreen},    {"foot_l", kPurple},  {"foot_r", kCyan},   {"palm", kBrown},
      {"thumb", kRed},       {"index", kOrange},   {"middle", kGreen},  {"ring", kPurple},
      {"little", kCyan},     {"forearm", kOlive},  {"shoulders", kBrown}, {"hips", kPink},
      {"foot_fl", kOrange},  {"foot_fr", kGreen},  {"foot_hl", kPurple}, {"foot_hr", kCyan},
      {"tail", kOlive}};
  return m;
}

}  // namespace

std::vector<std::string> parseViews(const std::string& spec) {
  std::vector<std::string> views;
  std::stringstream ss(spec);
  for (std::string v; std::getline(ss, v, ',');) {
    v.erase(0, v.find_first_not_of(" \t"));
    v.erase(v.find_last_not_of(" \t") + 1);
    if (v.empty()) continue;
    if (v == "all") {
      for (const char* a : {"front", "side", "top", "back"}) views.emplace_back(a);
    } else if (v == "front" || v == "side" || v == "top" || v == "back") {
      views.push_back(v);
    } else {
      throw InputError("--view: unknown view '" + v +
                       "' (expected front, side, top, back, a comma list of them, or all)");
    }
  }
  if (views.empty()) throw InputError("--view: no view given (expected front, side, top, back or all)");
  if (views.size() > 4) throw InputError("--view: at most 4 views in one picture, got '" + spec + "'");
  return views;
}

Eigen::Vector3d partColour(const std::string& name) {
  const auto& fixed = builtinColours();
  auto it = fixed.find(name);
  if (it != fixed.end()) return kPalette[static_cast<std::size_t>(it->second)];
  std::uint32_t hash = 2166136261u;  // FNV-1a
  for (unsigned char ch : name) hash = (hash ^ ch) * 16777619u;
  return kPalette[hash % kPalette.size()];
}

std::string frameTitle(const FrameResult& r) {
  std::ostringstream t;
  t << "frame " << r.frame;
  if (!r.model.empty()) t << "  |  " << r.model;
  if (r.matched) {
    t << "  |  matched";
  } else if (r.partial) {
    t << "  |  partial, not found:";
    for (const std::string& m : r.missing) t << " " << m;
  } else {
    t << "  |  aborted";
    const std::string reason = toString(r.reason);
    if (!reason.empty()) t << ": " << reason;
  }
  if (r.distance) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "  |  distance %.3g (threshold %.3g)", *r.distance,
                  r.threshold);
    t << buf;
  }
  if (r.confidence) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "  |  confidence %.2f", *r.confidence);
    t << buf;
  }
  if (!r.matched && !r.message.empty()) t << "\n" << r.message;
  return t.str();
}

std::string wrapLines(const std::string& text, std::size_t width) {
  width = std::max<std::size_t>(1, width);
  std::string out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    std::string line = text.substr(start, end - start);
    if (start > 0) out += '\n';
    while (line.size() > width) {
      // The last space that keeps the line within the width, else a cut.
      std::size_t cut = line.rfind(' ', width);
      const bool at_space = cut != std::string::npos && cut > 0;
      if (!at_space) cut = width;
      const std::size_t next = at_space ? line.find_first_not_of(' ', cut) : cut;
      if (next == std::string::npos) {  // only spaces past the cut
        line.resize(cut);
        break;
      }
      out += line.substr(0, cut) + '\n';
      line = line.substr(next);
    }
    out += line;
    if (end == text.size()) break;
    start = end + 1;
  }
  return out;
}

Scene sceneOf(const FrameResult& result, const Eigen::Vector3d& up) {
  Scene s;
  s.parts = result.parts;
  if (result.tree) s.tree = &*result.tree;
  s.title = frameTitle(result);
  s.up = up;
  return s;
}

}  // namespace topopose::render
