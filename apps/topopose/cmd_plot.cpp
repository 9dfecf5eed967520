// topopose plot: a take at a glance, as a PNG timeline.
#include "batch.h"
#include "cli_util.h"
#include "command.h"

#include "topopose/common/error.h"
#include "topopose/io/result_io.h"
#include "topopose/render/timeline.h"

#include <filesystem>
#include <iostream>
#include <memory>

namespace fs = std::filesystem;

namespace topopose::app {

namespace {

// The frames OUT/track.json says the sequence pass changed (none without it).
std::vector<int> changedFrames(const std::string& out_dir) {
  const fs::path path = fs::path(out_dir) / "track.json";
  std::vector<int> frames;
  if (!fs::exists(path)) return frames;
  const auto j = io::readJsonFile(path.string());
  if (!j.contains("per_frame") || !j["per_frame"].is_array())
    throw InputError(path.string() + ": key \"per_frame\": expected an array (FORMATS.md section 3)");
  for (const auto& f : j["per_frame"])
    if (f.is_object() && f.value("changed", false) && f.contains("frame") && f["frame"].is_number_integer())
      frames.push_back(f["frame"].get<int>());
  return frames;
}

std::function<int()> setup(CLI::App& sub) {
  struct Options {
    std::string out, png, parts, size = "1400x700", up;
  };
  auto o = std::make_shared<Options>();
  sub.add_option("OUT", o->out, "the --out folder of topopose run")->required();
  sub.add_option("--out", o->png, "the PNG to write (default: OUT/timeline.png)");
  sub.add_option("--parts", o->parts, "parts to draw, comma-separated (default: every part)");
  sub.add_option("--size", o->size, "WxH in pixels (at least 400x300)")->capture_default_str();
  sub.add_option("--up", o->up, "X,Y,Z: the direction heights are measured along (default: the "
                               "results' up, else 0,0,1)");
  return [o]() {
    const std::vector<FrameResult> results = readResults(o->out);
    render::TimelineOptions opt;
    const auto x = o->size.find('x');
    try {
      if (x == std::string::npos) throw std::invalid_argument(o->size);
      std::size_t u1 = 0, u2 = 0;
      opt.width = std::stoi(o->size.substr(0, x), &u1);
      opt.height = std::stoi(o->size.substr(x + 1), &u2);
      if (u1 != x || u2 != o->size.size() - x - 1) throw std::invalid_argument(o->size);
    } catch (const std::logic_error&) {
      throw InputError("--size: expected WxH (e.g. 1400x700), got \"" + o->size + "\"");
    }
    if (opt.width < 400 || opt.height < 300 || opt.width > 16384 || opt.height > 16384)
      throw InputError("--size: expected 400x300 to 16384x16384, got " + o->size);
    if (!o->parts.empty()) {
      for (const std::string& p : splitList(o->parts)) opt.parts.push_back(p);
      for (const std::string& p : opt.parts) {
        bool found = false;
        for (const FrameResult& r : results)
          for (const LabelledPart& q : r.parts) found = found || q.name == p;
        if (!found) throw InputError("--parts: no result labels a part \"" + p + "\"");
      }
    }
    opt.changed_frames = changedFrames(o->out);
    const Eigen::Vector3d up = o->up.empty() ? settingVector(results, "up").value_or(Eigen::Vector3d::UnitZ())
                                             : parseVec3(o->up, "--up");
    if (!(up.norm() > 0)) throw InputError("--up: expected a non-zero direction");
    const std::string png = o->png.empty() ? (fs::path(o->out) / "timeline.png").string() : o->png;
    render::renderTimeline(results, up, opt, png);
    std::cout << "wrote " << png << " (" << results.size() << " frames, " << opt.width << "x"
              << opt.height << ")\n";
    return 0;
  };
}

TOPOPOSE_COMMAND("plot", "draw a take's timeline: status per frame, each part's height (PNG)", setup);

}  // namespace
}  // namespace topopose::app
