#include "topopose/io/tree_io.h"

#include "json_util.h"
#include "topopose/io/result_io.h"

namespace topopose::io {

using detail::jsonError;
using detail::need;
using json = nlohmann::ordered_json;

json treeToJson(const SkeletonTree& tree) {
  json vertices = json::array();
  for (const TreeVertex& v : tree.vertices) {
    json jv = {{"id", v.id}, {"position", detail::toJson(v.position)}, {"kind", toString(v.kind)}};
    if (v.anchor) jv["anchor"] = true;
    if (v.cut) jv["cut"] = true;
    if (v.tip_capped) jv["tip_capped"] = true;
    if (v.tip) jv["tip"] = detail::toJson(*v.tip);
    vertices.push_back(jv);
  }
  json edges = json::array();
  for (const TreeEdge& e : tree.edges) {
    json je = {{"a", e.a}, {"b", e.b}, {"weight", e.weight}, {"infinite", e.infinite}};
    if (e.radius > 0) {  // 0: unknown (a tree built without its hull)
      je["radius"] = e.radius;
      je["radius_a"] = e.radius_a;
      je["radius_b"] = e.radius_b;
    }
    edges.push_back(je);
  }
  json j = {{"vertices", vertices}, {"edges", edges}};
  if (tree.cycles_broken > 0 || !tree.cycle_cuts.empty()) {
    j["cycles_broken"] = tree.cycles_broken;
    json cuts = json::array();
    for (const auto& c : tree.cycle_cuts) cuts.push_back(detail::toJson(c));
    j["cycle_cuts"] = cuts;
  }
  if (tree.bumps_pruned > 0) j["bumps_pruned"] = tree.bumps_pruned;
  if (tree.has_cycle) j["has_cycle"] = true;
  return j;
}

SkeletonTree treeFromJson(const json& j, const std::string& source) {
  SkeletonTree tree;
  const json& vs = need(j, "vertices", source, "");
  if (!vs.is_array()) throw jsonError(source, "vertices", "expected an array");
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const std::string where = "vertices[" + std::to_string(i) + "]";
    const json& jv = vs[i];
    TreeVertex v;
    const json& id = need(jv, "id", source, where);
    if (!id.is_number_integer() || id.get<long long>() != static_cast<long long>(i))
      throw jsonError(source, where + ".id",
                      "expected " + std::to_string(i) + " (ids are 0..n-1 in order)");
    v.id = static_cast<int>(i);
    v.position = detail::vec3(need(jv, "position", source, where), source, where + ".position");
    if (jv.contains("kind")) {
      if (!jv["kind"].is_string()) throw jsonError(source, where + ".kind", "expected a string");
      const auto k = vertexKindFromString(jv["kind"].get<std::string>());
      if (!k)
        throw jsonError(source, where + ".kind",
                        "expected ending, junction, isolated or linking, got " + jv["kind"].dump());
      v.kind = *k;
    }
    if (jv.contains("anchor")) {
      if (!jv["anchor"].is_boolean()) throw jsonError(source, where + ".anchor", "expected a boolean");
      v.anchor = jv["anchor"].get<bool>();
    }
    if (jv.contains("cut")) {
      if (!jv["cut"].is_boolean()) throw jsonError(source, where + ".cut", "expected a boolean");
      v.cut = jv["cut"].get<bool>();
    }
    if (jv.contains("tip_capped")) {
      if (!jv["tip_capped"].is_boolean())
        throw jsonError(source, where + ".tip_capped", "expected a boolean");
      v.tip_capped = jv["tip_capped"].get<bool>();
    }
    if (jv.contains("tip") && !jv["tip"].is_null())
      v.tip = detail::vec3(jv["tip"], source, where + ".tip");
    tree.vertices.push_back(v);
  }
  const json& es = need(j, "edges", source, "");
  if (!es.is_array()) throw jsonError(source, "edges", "expected an array");
  for (std::size_t i = 0; i < es.size(); ++i) {
    const std::string where = "edges[" + std::to_string(i) + "]";
    const json& je = es[i];
    TreeEdge e;
    for (auto [key, field] : {std::pair<const char*, int*>{"a", &e.a}, {"b", &e.b}}) {
      const json& x = need(je, key, source, where);
      if (!x.is_number_integer() || x.get<long long>() < 0 ||
          x.get<long long>() >= static_cast<long long>(tree.vertices.size()))
        throw jsonError(source, where + "." + key, "expected a vertex id, got " + x.dump());
      *field = x.get<int>();
    }
    if (e.a == e.b) throw jsonError(source, where, "an edge must join two different vertices");
    if (je.contains("infinite")) {
      if (!je["infinite"].is_boolean())
        throw jsonError(source, where + ".infinite", "expected a boolean");
      e.infinite = je["infinite"].get<bool>();
    }
    const json& w = need(je, "weight", source, where);
    if (w.is_string() && w.get<std::string>() == "inf") {
      e.infinite = true;
    } else {
      e.weight = detail::number(w, source, where + ".weight");
      if (e.weight < 0) throw jsonError(source, where + ".weight", "must not be negative");
    }
    // Optional hull radii (absent: 0, unknown).
    for (auto [key, field] : {std::pair<const char*, double*>{"radius", &e.radius},
                              {"radius_a", &e.radius_a},
                              {"radius_b", &e.radius_b}}) {
      if (!je.contains(key)) continue;
      const std::string at = where + "." + key;
      *field = detail::number(je[key], source, at);
      if (*field < 0)
        throw jsonError(source, at, "expected a radius of 0 or more, got " + je[key].dump());
    }
    tree.edges.push_back(e);
  }
  if (j.contains("cycles_broken") && j["cycles_broken"].is_number_integer())
    tree.cycles_broken = j["cycles_broken"].get<int>();
  if (j.contains("cycle_cuts") && j["cycle_cuts"].is_array())
    for (std::size_t i = 0; i < j["cycle_cuts"].size(); ++i)
      tree.cycle_cuts.push_back(
          detail::vec3(j["cycle_cuts"][i], source, "cycle_cuts[" + std::to_string(i) + "]"));
  if (j.contains("has_cycle") && j["has_cycle"].is_boolean()) tree.has_cycle = j["has_cycle"];
  if (j.contains("bumps_pruned") && j["bumps_pruned"].is_number_integer())
    tree.bumps_pruned = j["bumps_pruned"].get<int>();
  return tree;
}

SkeletonTree readTree(const std::string& path) {
  const json j = readJsonFile(path);
  if (j.is_object() && j.contains("tree") && !j.contains("vertices")) {
    if (j["tree"].is_null()) throw jsonError(path, "tree", "is null: this result has no tree");
    return treeFromJson(j["tree"], path);
  }
  return treeFromJson(j, path);
}

void writeTree(const SkeletonTree& tree, const std::string& path) {
  writeJsonFile(treeToJson(tree), path);
}

}  // namespace topopose::io
