#include "topopose/io/result_io.h"

#include "json_util.h"
#include "topopose/io/files.h"
#include "topopose/io/tree_io.h"

namespace topopose::io {

using detail::jsonError;
using detail::need;
using json = nlohmann::ordered_json;

namespace {

json partsToJson(const std::vector<LabelledPart>& parts) {
  json out = json::array();
  for (const LabelledPart& p : parts) {
    json jp = {{"name", p.name},
               {"position", detail::toJson(p.position)},
               {"skeleton_position", detail::toJson(p.skeleton_position)}};
    if (p.vertex >= 0) jp["vertex"] = p.vertex;
    if (p.confidence) jp["confidence"] = *p.confidence;
    out.push_back(jp);
  }
  return out;
}

std::vector<LabelledPart> partsFromJson(const json& parts, const std::string& source,
                                        const std::string& key) {
  if (!parts.is_array()) throw jsonError(source, key, "expected an array");
  std::vector<LabelledPart> out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string where = key + "[" + std::to_string(i) + "]";
    LabelledPart p;
    const json& name = need(parts[i], "name", source, where);
    if (!name.is_string()) throw jsonError(source, where + ".name", "expected a string");
    p.name = name;
    p.position =
        detail::vec3(need(parts[i], "position", source, where), source, where + ".position");
    p.skeleton_position =
        parts[i].contains("skeleton_position")
            ? detail::vec3(parts[i]["skeleton_position"], source, where + ".skeleton_position")
            : p.position;
    if (parts[i].contains("vertex") && parts[i]["vertex"].is_number_integer())
      p.vertex = parts[i]["vertex"];
    if (parts[i].contains("confidence") && !parts[i]["confidence"].is_null())
      p.confidence = detail::number(parts[i]["confidence"], source, where + ".confidence");
    out.push_back(p);
  }
  return out;
}

TrackInfo trackFromJson(const json& t, const std::string& source) {
  if (!t.is_object()) throw jsonError(source, "track", "expected an object");
  TrackInfo info;
  const json& labelling = need(t, "labelling", source, "track");
  if (!labelling.is_number_integer() || labelling.get<long long>() < 0 ||
      labelling.get<long long>() > 1000000)
    throw jsonError(source, "track.labelling", "expected an index (0, 1, ...)");
  info.labelling = labelling.get<int>();
  for (const auto& [key, flag] :
       {std::pair<const char*, bool*>{"changed", &info.changed}, {"lifted", &info.lifted}}) {
    const json& b = need(t, key, source, "track");
    if (!b.is_boolean()) throw jsonError(source, std::string("track.") + key, "expected true or false");
    *flag = b.get<bool>();
  }
  for (const auto& [key, list] : {std::pair<const char*, std::vector<std::string>*>{
                                      "swapped", &info.swapped},
                                  {"jumps", &info.jumps}}) {
    const json& a = need(t, key, source, "track");
    if (!a.is_array()) throw jsonError(source, std::string("track.") + key, "expected an array of part names");
    for (const json& n : a) {
      if (!n.is_string())
        throw jsonError(source, std::string("track.") + key, "expected part names, got " + n.dump());
      list->push_back(n.get<std::string>());
    }
  }
  const json& why = need(t, "why", source, "track");
  if (!why.is_string()) throw jsonError(source, "track.why", "expected a string");
  info.why = why.get<std::string>();
  return info;
}

}  // namespace

json resultToJson(const FrameResult& r) {
  json j;
  j["frame"] = r.frame;
  j["status"] = r.status();
  j["reason"] = r.matched || r.partial || r.reason == AbortReason::None ? json(nullptr)
                                                                        : json(toString(r.reason));
  j["message"] = r.message;
  if (r.partial || (r.reason == AbortReason::Ambiguous && !r.missing.empty()))
    j["missing"] = r.missing;
  j["confidence"] = r.confidence ? json(*r.confidence) : json(nullptr);
  j["distance"] = r.distance ? json(*r.distance) : json(nullptr);
  j["threshold"] = r.threshold;
  j["model"] = r.model;
  if (r.grid) {
    j["grid"] = {{"dims", {r.grid->dims.x(), r.grid->dims.y(), r.grid->dims.z()}},
                 {"voxel_size", r.grid->voxel_size},
                 {"origin", detail::toJson(r.grid->origin)}};
    if (r.grid->first_grid > 0)
      j["grid"]["fitted"] = {{"first_grid", r.grid->first_grid},
                             {"limb_radius", r.grid->limb_radius > 0 ? json(r.grid->limb_radius)
                                                                     : json(nullptr)}};
  } else {
    j["grid"] = nullptr;
  }
  json t = json::object();
  for (const auto& [k, v] : r.timings_ms) t[k] = v;
  j["timings_ms"] = t;
  j["parts"] = partsToJson(r.parts);
  j["cycles_broken"] = r.cycles_broken;
  j["bumps_pruned"] = r.bumps_pruned;
  j["dropped"] = {{"components", r.dropped_components}, {"voxels", r.dropped_voxels}};
  if (!r.labellings.empty()) {
    json ls = json::array();
    for (const Labelling& l : r.labellings)
      ls.push_back({{"distance", l.distance}, {"parts", partsToJson(l.parts)}});
    j["labellings"] = ls;
  }
  if (!r.hypotheses.empty()) {
    json hs = json::array();
    for (const HypothesisInfo& h : r.hypotheses)
      hs.push_back({{"name", h.name},
                    {"status", h.status},
                    {"distance", h.distance ? json(*h.distance) : json(nullptr)}});
    j["hypotheses"] = {{"tried", r.hypotheses.size()}, {"chosen", r.hypothesis}, {"list", hs}};
  }
  if (r.track)
    j["track"] = {{"labelling", r.track->labelling}, {"changed", r.track->changed},
                  {"lifted", r.track->lifted},       {"swapped", r.track->swapped},
                  {"jumps", r.track->jumps},         {"why", r.track->why}};
  j["tree"] = r.tree ? treeToJson(*r.tree) : json(nullptr);
  if (!r.settings.empty()) {
    json settings = json::object();
    for (const auto& [name, value] : r.settings) settings[name] = json::parse(value);
    j["settings"] = settings;
  }
  return j;
}

FrameResult resultFromJson(const json& j, const std::string& source) {
  FrameResult r;
  const json& frame = need(j, "frame", source, "");
  if (!frame.is_number_integer()) throw jsonError(source, "frame", "expected an integer");
  r.frame = frame.get<int>();
  const json& status = need(j, "status", source, "");
  if (status != "matched" && status != "partial" && status != "aborted")
    throw jsonError(source, "status",
                    "expected \"matched\", \"partial\" or \"aborted\", got " + status.dump());
  r.matched = status == "matched";
  r.partial = status == "partial";
  if (j.contains("missing")) {
    const json& missing = j["missing"];
    if (!missing.is_array()) throw jsonError(source, "missing", "expected an array of part names");
    for (const json& m : missing) {
      if (!m.is_string())
        throw jsonError(source, "missing", "expected part names, got " + m.dump());
      r.missing.push_back(m.get<std::string>());
    }
  }
  if (j.contains("confidence") && !j["confidence"].is_null())
    r.confidence = detail::number(j["confidence"], source, "confidence");
  if (j.contains("reason") && !j["reason"].is_null()) {
    const json& reason = j["reason"];
    const auto rr =
        reason.is_string() ? abortReasonFromString(reason.get<std::string>()) : std::nullopt;
    if (!rr) throw jsonError(source, "reason", "unknown reason " + reason.dump());
    r.reason = *rr;
  }
  if (j.contains("message") && j["message"].is_string()) r.message = j["message"];
  if (j.contains("distance") && !j["distance"].is_null())
    r.distance = detail::number(j["distance"], source, "distance");
  if (j.contains("threshold")) r.threshold = detail::number(j["threshold"], source, "threshold");
  if (j.contains("model") && j["model"].is_string()) r.model = j["model"];
  if (j.contains("grid") && !j["grid"].is_null()) {
    const json& g = j["grid"];
    GridInfo gi;
    const json& dims = need(g, "dims", source, "grid");
    if (!dims.is_array() || dims.size() != 3)
      throw jsonError(source, "grid.dims", "expected [nx, ny, nz]");
    for (int i = 0; i < 3; ++i) {
      const double d = detail::number(dims[static_cast<std::size_t>(i)], source, "grid.dims");
      // Range first: a double beyond int's converts to nothing defined.
      if (!(d >= 0 && d <= 1e6) || d != std::floor(d))
        throw jsonError(source, "grid.dims",
                        "expected three integers 0..1000000, got " + dims.dump());
      gi.dims[i] = static_cast<int>(d);
    }
    gi.voxel_size =
        detail::number(need(g, "voxel_size", source, "grid"), source, "grid.voxel_size");
    gi.origin = detail::vec3(need(g, "origin", source, "grid"), source, "grid.origin");
    if (g.contains("fitted") && g["fitted"].is_object()) {
      const json& fit = g["fitted"];
      const double first =
          detail::number(need(fit, "first_grid", source, "grid.fitted"), source, "grid.fitted.first_grid");
      if (!(first >= 1 && first <= 1e6) || first != std::floor(first))
        throw jsonError(source, "grid.fitted.first_grid", "expected an integer 1..1000000");
      gi.first_grid = static_cast<int>(first);
      const json& radius = need(fit, "limb_radius", source, "grid.fitted");
      if (!radius.is_null())
        gi.limb_radius = detail::number(radius, source, "grid.fitted.limb_radius");
    }
    r.grid = gi;
  }
  if (j.contains("timings_ms") && j["timings_ms"].is_object())
    for (const auto& [k, v] : j["timings_ms"].items())
      if (v.is_number()) r.timings_ms[k] = v.get<double>();
  r.parts = partsFromJson(need(j, "parts", source, ""), source, "parts");
  if (j.contains("labellings") && !j["labellings"].is_null()) {
    const json& ls = j["labellings"];
    if (!ls.is_array()) throw jsonError(source, "labellings", "expected an array");
    for (std::size_t i = 0; i < ls.size(); ++i) {
      const std::string where = "labellings[" + std::to_string(i) + "]";
      Labelling l;
      l.distance =
          detail::number(need(ls[i], "distance", source, where), source, where + ".distance");
      l.parts = partsFromJson(need(ls[i], "parts", source, where), source, where + ".parts");
      r.labellings.push_back(std::move(l));
    }
  }
  if (j.contains("cycles_broken") && j["cycles_broken"].is_number_integer())
    r.cycles_broken = j["cycles_broken"];
  if (j.contains("bumps_pruned") && j["bumps_pruned"].is_number_integer())
    r.bumps_pruned = j["bumps_pruned"];
  if (j.contains("dropped") && j["dropped"].is_object()) {
    const json& d = j["dropped"];
    for (const auto& [key, field] :
         {std::pair<const char*, std::size_t*>{"components", &r.dropped_components},
          {"voxels", &r.dropped_voxels}})
      if (d.contains(key)) {
        const double v = detail::number(d[key], source, std::string("dropped.") + key);
        if (!(v >= 0 && v <= 1e15) || v != std::floor(v))
          throw jsonError(source, std::string("dropped.") + key, "expected a count");
        *field = static_cast<std::size_t>(v);
      }
  }
  if (j.contains("tree") && !j["tree"].is_null()) r.tree = treeFromJson(j["tree"], source);
  if (j.contains("hypotheses") && j["hypotheses"].is_object()) {
    const json& h = j["hypotheses"];
    if (h.contains("chosen") && h["chosen"].is_number_integer()) r.hypothesis = h["chosen"];
    if (h.contains("list") && h["list"].is_array())
      for (const json& e : h["list"]) {
        HypothesisInfo info;
        if (e.contains("name") && e["name"].is_string()) info.name = e["name"];
        if (e.contains("status") && e["status"].is_string()) info.status = e["status"];
        if (e.contains("distance") && e["distance"].is_number())
          info.distance = e["distance"].get<double>();
        r.hypotheses.push_back(info);
      }
  }
  if (j.contains("track") && !j["track"].is_null()) r.track = trackFromJson(j["track"], source);
  if (j.contains("settings")) {
    const json& settings = j["settings"];
    if (!settings.is_object()) throw jsonError(source, "settings", "expected an object");
    for (const auto& [name, value] : settings.items()) r.settings.emplace_back(name, value.dump());
  }
  return r;
}

json readJsonFile(const std::string& path) {
  return detail::parseJson<json>(readTextFile(path, kMaxJsonFileBytes), path);
}

void writeJsonFile(const json& j, const std::string& path) {
  writeFileAtomic(path, j.dump(2) + "\n");
}

FrameResult readResult(const std::string& path) { return resultFromJson(readJsonFile(path), path); }

void writeResult(const FrameResult& result, const std::string& path) {
  writeJsonFile(resultToJson(result), path);
}

}  // namespace topopose::io
