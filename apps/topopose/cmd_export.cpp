// topopose export: the labelled parts of a run as trajectories, one row per
// frame, in a TRC marker file (OpenSim, Pose2Sim) and/or a CSV table.
#include "batch.h"
#include "command.h"
#include "model_spec.h"

#include "topopose/common/error.h"
#include "topopose/io/files.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

namespace topopose::app {

namespace {

struct Options {
  std::string results, trc, csv, units = "m";
  double fps = 0.0;
};

// The parts to write, in the model's order (the union of the labelled names,
// sorted, when the model is not built in).
std::vector<std::string> partColumns(const std::vector<FrameResult>& results) {
  std::vector<std::string> names;
  for (const FrameResult& r : results)
    for (const LabelledPart& p : r.parts)
      if (std::find(names.begin(), names.end(), p.name) == names.end()) names.push_back(p.name);
  std::sort(names.begin(), names.end());
  for (const FrameResult& r : results) {
    if (r.model.empty()) continue;
    try {
      return loadModel(r.model).parts;
    } catch (const InputError&) {
      break;  // a model file run was given: the labelled names will do
    }
  }
  return names;
}

const LabelledPart* findPart(const FrameResult& r, const std::string& name) {
  for (const LabelledPart& p : r.parts)
    if (p.name == name) return &p;
  return nullptr;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

// TRC (Motion Analysis's Track Row Column, as OpenSim reads it): three header
// lines, two rows of column labels, a blank row, then per frame its number,
// its time and x, y, z of every marker; tab separated; a missing marker's
// cells are empty.
std::string toTrc(const std::vector<FrameResult>& results, const std::vector<std::string>& parts,
                  const Options& o, const std::string& file_name) {
  std::ostringstream out;
  const int first = results.front().frame + 1;
  out << "PathFileType\t4\t(X/Y/Z)\t" << file_name << "\n";
  out << "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\t"
         "OrigNumFrames\n";
  out << number(o.fps) << "\t" << number(o.fps) << "\t" << results.size() << "\t" << parts.size()
      << "\t" << o.units << "\t" << number(o.fps) << "\t" << first << "\t" << results.size() << "\n";
  out << "Frame#\tTime";
  for (const std::string& p : parts) out << "\t" << p << "\t\t";
  out << "\n\t";
  for (std::size_t i = 1; i <= parts.size(); ++i) out << "\tX" << i << "\tY" << i << "\tZ" << i;
  out << "\n\n";
  for (const FrameResult& r : results) {
    out << r.frame + 1 << "\t" << number(r.frame / o.fps);
    for (const std::string& name : parts) {
      if (const LabelledPart* p = findPart(r, name))
        out << "\t" << number(p->position.x()) << "\t" << number(p->position.y()) << "\t"
            << number(p->position.z());
      else
        out << "\t\t\t";
    }
    out << "\n";
  }
  return out.str();
}

// CSV: frame, time (with --fps), status, then x, y, z of every part.
std::string toCsv(const std::vector<FrameResult>& results, const std::vector<std::string>& parts,
                  const Options& o) {
  std::ostringstream out;
  out << "frame" << (o.fps > 0 ? ",time" : "") << ",status";
  for (const std::string& p : parts) out << "," << p << "_x," << p << "_y," << p << "_z";
  out << "\n";
  for (const FrameResult& r : results) {
    out << r.frame;
    if (o.fps > 0) out << "," << number(r.frame / o.fps);
    out << "," << r.status();
    for (const std::string& name : parts) {
      if (const LabelledPart* p = findPart(r, name))
        out << "," << number(p->position.x()) << "," << number(p->position.y()) << ","
            << number(p->position.z());
      else
        out << ",,,";
    }
    out << "\n";
  }
  return out.str();
}

std::function<int()> setup(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("OUT", o->results, "the --out folder of topopose run")->required();
  sub.add_option("--trc", o->trc, "write a TRC marker file here");
  sub.add_option("--csv", o->csv, "write a CSV table here");
  sub.add_option("--fps", o->fps, "frames per second of the capture (TRC: required)")
      ->check(CLI::Range(1e-6, 1e6));
  sub.add_option("--units", o->units, "length unit written in the TRC header")
      ->capture_default_str();
  return [o]() {
    if (o->trc.empty() && o->csv.empty()) throw InputError("give --trc FILE, --csv FILE or both");
    if (!o->trc.empty() && !(o->fps > 0))
      throw InputError("--trc: a TRC file needs the frame rate: give --fps");
    std::vector<FrameResult> results = readResults(o->results);
    std::sort(results.begin(), results.end(),
              [](const FrameResult& a, const FrameResult& b) { return a.frame < b.frame; });
    const std::vector<std::string> parts = partColumns(results);
    int labelled = 0;
    for (const FrameResult& r : results) labelled += !r.parts.empty();
    if (!o->trc.empty()) {
      const std::string name = o->trc.substr(o->trc.find_last_of('/') + 1);
      io::writeFileAtomic(o->trc, toTrc(results, parts, *o, name));
      std::cout << "written: " << o->trc << "\n";
    }
    if (!o->csv.empty()) {
      io::writeFileAtomic(o->csv, toCsv(results, parts, *o));
      std::cout << "written: " << o->csv << "\n";
    }
    std::cout << results.size() << " frames (" << labelled << " with parts), " << parts.size()
              << " parts\n";
    return 0;
  };
}

TOPOPOSE_COMMAND("export", "write a run's labelled parts as trajectories (TRC marker file, CSV)",
                 setup);

}  // namespace
}  // namespace topopose::app
