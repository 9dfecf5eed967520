#include "topopose/io/model_io.h"

#include "json_util.h"
#include "topopose/common/error.h"
#include "topopose/io/result_io.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

namespace topopose::io {

using detail::jsonError;
using json = nlohmann::ordered_json;
namespace fs = std::filesystem;

const std::vector<std::string>& builtinModelNames() {
  static const std::vector<std::string> names = {"human", "hand", "quadruped"};
  return names;
}

namespace {

std::string executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

int partOf(const ModelTree& m, const json& v, const std::string& source, const std::string& key) {
  if (!v.is_string()) throw jsonError(source, key, "expected a part name, got " + v.dump());
  const int i = m.partIndex(v.get<std::string>());
  if (i < 0)
    throw jsonError(source, key, "unknown part \"" + v.get<std::string>() + "\" (not in \"parts\")");
  return i;
}

std::vector<int> partList(const ModelTree& m, const json& v, const std::string& source,
                          const std::string& key) {
  if (!v.is_array()) throw jsonError(source, key, "expected an array of part names");
  std::vector<int> out;
  for (std::size_t i = 0; i < v.size(); ++i)
    out.push_back(partOf(m, v[i], source, key + "[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace

std::vector<std::string> modelSearchDirs(const std::string& data_dir) {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("TOPOPOSE_MODELS_DIR"); env && *env) dirs.emplace_back(env);
  const std::string exe = executableDir();
  // The tool's front end is installed in bin/, its full tool in libexec/topopose/.
  for (const char* up : {"..", "../.."}) {
    const fs::path installed = fs::path(exe) / up / "share" / "topopose" / "models";
    std::error_code ec;
    if (!exe.empty() && fs::is_directory(installed, ec)) {
      dirs.push_back(installed.lexically_normal().string());
      break;
    }
  }
  if (!data_dir.empty()) dirs.push_back((fs::path(data_dir) / "models").string());
  return dirs;
}

std::string resolveModelPath(const std::string& name_or_path,
                             const std::vector<std::string>& search_dirs) {
  const bool looks_like_path = name_or_path.find('/') != std::string::npos ||
                               fs::path(name_or_path).extension() == ".json";
  if (looks_like_path) return name_or_path;
  for (const std::string& dir : search_dirs) {
    const fs::path p = fs::path(dir) / (name_or_path + ".json");
    if (fs::exists(p)) return p.string();
  }
  if (fs::exists(name_or_path)) return name_or_path;
  std::string where;
  for (const std::string& d : search_dirs) where += (where.empty() ? "" : ", ") + d;
  std::string names;
  for (const std::string& n : builtinModelNames()) names += (names.empty() ? "" : ", ") + n;
  throw InputError("model \"" + name_or_path + "\": not a model file and no built-in model of " +
                   "that name (built-ins: " + names + "; searched: " +
                   (where.empty() ? "nowhere" : where) + ")");
}

namespace {

// The phases of modelFromJson, each on the keys FORMATS.md section 5 gives
// it, each throwing InputError naming the file and key.

// "parts": the names, each once.
void readParts(const json& j, const std::string& source, ModelTree& m) {
  const json& parts = detail::need(j, "parts", source, "");
  if (!parts.is_array() || parts.empty())
    throw jsonError(source, "parts", "expected a non-empty array of part names");
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string key = "parts[" + std::to_string(i) + "]";
    if (!parts[i].is_string() || parts[i].get<std::string>().empty())
      throw jsonError(source, key, "expected a non-empty part name, got " + parts[i].dump());
    const std::string p = parts[i].get<std::string>();
    if (m.partIndex(p) >= 0) throw jsonError(source, key, "part \"" + p + "\" is listed twice");
    m.parts.push_back(p);
  }
}

// "edges" between the parts, with lengths ("inf" for an infinite limb) and
// thicknesses; true when one is infinite.
bool readEdges(const json& j, const std::string& source, ModelTree& m) {
  const json& edges = detail::need(j, "edges", source, "");
  if (!edges.is_array()) throw jsonError(source, "edges", "expected an array");
  bool any_infinite = false;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const std::string where = "edges[" + std::to_string(i) + "]";
    const json& je = edges[i];
    ModelEdge e;
    e.a = partOf(m, detail::need(je, "a", source, where), source, where + ".a");
    e.b = partOf(m, detail::need(je, "b", source, where), source, where + ".b");
    if (e.a == e.b) throw jsonError(source, where, "an edge must join two different parts");
    const json& len = detail::need(je, "length", source, where);
    if (len.is_string()) {
      if (len.get<std::string>() != "inf")
        throw jsonError(source, where + ".length", "expected a number or \"inf\", got " + len.dump());
      e.infinite = true;
      any_infinite = true;
    } else {
      e.length = detail::number(len, source, where + ".length");
      if (e.length < 0)
        throw jsonError(source, where + ".length",
                        "negative length " + len.dump() + " (lengths are >= 0)");
    }
    if (je.contains("thickness")) {
      e.thickness = detail::number(je["thickness"], source, where + ".thickness");
      if (!(e.thickness >= 0))
        throw jsonError(source, where + ".thickness",
                        "expected a relative thickness >= 0, got " + je["thickness"].dump());
    }
    m.edges.push_back(e);
  }
  return any_infinite;
}

// The edges must make a tree over the parts: say which way they fail.
void requireTree(const ModelTree& m, const std::string& source) {
  if (m.isTree()) return;
  // Too few or too many edges, or a cycle and a part left out.
  const std::size_t n = m.parts.size();
  std::string why = "the edges do not form a tree over the parts: ";
  if (m.edges.size() != n - 1)
    why += std::to_string(m.edges.size()) + " edges for " + std::to_string(n) +
           " parts (a tree needs " + std::to_string(n - 1) + ")";
  else
    why += "they make a cycle and leave a part unconnected";
  throw jsonError(source, "edges", why);
}

// "coordinate_constraints": a part above, below or along a direction from
// the part it joins.
void readCoordinateConstraints(const json& j, const std::string& source, ModelTree& m) {
  if (!j.contains("coordinate_constraints")) return;
  const json& cs = j["coordinate_constraints"];
  if (!cs.is_array()) throw jsonError(source, "coordinate_constraints", "expected an array");
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const std::string where = "coordinate_constraints[" + std::to_string(i) + "]";
    CoordinateConstraint c;
    c.part = partOf(m, detail::need(cs[i], "part", source, where), source, where + ".part");
    c.of = partOf(m, detail::need(cs[i], "of", source, where), source, where + ".of");
    if (c.part == c.of) throw jsonError(source, where, "\"part\" and \"of\" must differ");
    const json& d = detail::need(cs[i], "direction", source, where);
    if (d.is_string() && d.get<std::string>() == "up") {
      c.direction = CoordinateConstraint::Direction::Up;
    } else if (d.is_string() && d.get<std::string>() == "down") {
      c.direction = CoordinateConstraint::Direction::Down;
    } else if (d.is_array()) {
      c.direction = CoordinateConstraint::Direction::Explicit;
      c.explicit_direction = detail::vec3(d, source, where + ".direction");
      if (c.explicit_direction.norm() == 0)
        throw jsonError(source, where + ".direction", "a zero vector is not a direction");
    } else {
      throw jsonError(source, where + ".direction",
                      "bad direction " + d.dump() + " (expected \"up\", \"down\" or [x, y, z])");
    }
    if (cs[i].contains("margin")) {
      c.margin = detail::number(cs[i]["margin"], source, where + ".margin");
      if (!(c.margin >= 0 && c.margin < 1))
        throw jsonError(source, where + ".margin",
                        "expected a fraction of the edge's length in [0, 1), got " +
                            cs[i]["margin"].dump());
    }
    bool adjacent = false;
    for (const ModelEdge& e : m.edges)
      adjacent |= (e.a == c.part && e.b == c.of) || (e.a == c.of && e.b == c.part);
    if (!adjacent)
      throw jsonError(source, where,
                      "parts \"" + m.parts[static_cast<std::size_t>(c.part)] + "\" and \"" +
                          m.parts[static_cast<std::size_t>(c.of)] +
                          "\" are not joined by an edge (a coordinate constraint applies to a "
                          "model edge)");
    m.coordinate_constraints.push_back(c);
  }
}

// "between_constraints" (chains of 3 or more parts) and "between_rule".
void readBetween(const json& j, const std::string& source, ModelTree& m) {
  if (j.contains("between_constraints")) {
    const json& bs = j["between_constraints"];
    if (!bs.is_array()) throw jsonError(source, "between_constraints", "expected an array");
    for (std::size_t i = 0; i < bs.size(); ++i) {
      const std::string key = "between_constraints[" + std::to_string(i) + "]";
      std::vector<int> chain = partList(m, bs[i], source, key);
      if (chain.size() < 3) throw jsonError(source, key, "a chain needs at least 3 parts");
      for (std::size_t a = 0; a < chain.size(); ++a)
        for (std::size_t b = a + 1; b < chain.size(); ++b)
          if (chain[a] == chain[b])
            throw jsonError(source, key,
                            "part \"" + m.parts[static_cast<std::size_t>(chain[a]) ] +
                                "\" appears twice");
      m.between_constraints.push_back(chain);
    }
  }
  if (j.contains("between_rule")) {
    const json& r = j["between_rule"];
    if (!r.is_string() || (r != "ball" && r != "fan"))
      throw jsonError(source, "between_rule", "expected \"ball\" or \"fan\"");
    m.between_rule = r == "fan" ? ModelTree::BetweenRule::Fan : ModelTree::BetweenRule::Ball;
    if (m.between_rule == ModelTree::BetweenRule::Fan && m.complete)
      throw jsonError(source, "between_rule",
                      "\"fan\" needs an incomplete model (its infinite limb is the root the fan is "
                      "measured from)");
  }
}

// "symmetric" groups, "facing" and "chirality".
void readSymmetry(const json& j, const std::string& source, ModelTree& m) {
  if (j.contains("symmetric")) {
    const json& ss = j["symmetric"];
    if (!ss.is_array()) throw jsonError(source, "symmetric", "expected an array of part groups");
    std::vector<bool> used(m.parts.size(), false);
    for (std::size_t i = 0; i < ss.size(); ++i) {
      const std::string key = "symmetric[" + std::to_string(i) + "]";
      std::vector<int> group = partList(m, ss[i], source, key);
      if (group.size() < 2) throw jsonError(source, key, "a group needs at least 2 parts");
      for (int p : group) {
        if (used[static_cast<std::size_t>(p)])
          throw jsonError(source, key,
                          "part \"" + m.parts[static_cast<std::size_t>(p)] +
                              "\" is already in a symmetric group");
        used[static_cast<std::size_t>(p)] = true;
      }
      m.symmetric.push_back(group);
    }
  }
  if (j.contains("facing")) m.facing = partList(m, j["facing"], source, "facing");
  if (j.contains("chirality") && !j["chirality"].is_null()) {
    const json& c = j["chirality"];
    const auto ch = c.is_string() ? chiralityFromString(c.get<std::string>()) : std::nullopt;
    if (!ch) throw jsonError(source, "chirality", "expected \"left\" or \"right\", got " + c.dump());
    m.chirality = *ch;
  }
  if (j.contains("resting_ends")) {
    const json& r = j["resting_ends"];
    if (r != "keep" && r != "drop")
      throw jsonError(source, "resting_ends", "expected \"keep\" or \"drop\", got " + r.dump());
    m.drop_resting_ends = r == "drop";
  }
  if (j.contains("end_slenderness")) {
    const json& e = j["end_slenderness"];
    if (!e.is_number() || !(e.get<double>() >= 0.0) || !std::isfinite(e.get<double>()))
      throw jsonError(source, "end_slenderness", "expected a number >= 0, got " + e.dump());
    m.end_slenderness = e.get<double>();
  }
}

}  // namespace

ModelTree modelFromJson(const json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source + ": a model file must hold a JSON object");
  ModelTree m;
  m.source = source;
  const json& name = detail::need(j, "name", source, "");
  if (!name.is_string()) throw jsonError(source, "name", "expected a string");
  m.name = name.get<std::string>();
  if (j.contains("description") && j["description"].is_string())
    m.description = j["description"].get<std::string>();
  if (j.contains("complete")) {
    if (!j["complete"].is_boolean()) throw jsonError(source, "complete", "expected true or false");
    m.complete = j["complete"].get<bool>();
  }
  readParts(j, source, m);
  const bool any_infinite = readEdges(j, source, m);
  requireTree(m, source);
  readCoordinateConstraints(j, source, m);
  readBetween(j, source, m);
  readSymmetry(j, source, m);
  if (m.complete && any_infinite)
    throw jsonError(source, "complete",
                    "a complete model cannot have an infinite edge (set \"complete\": false)");
  const std::string problem = m.check();
  if (!problem.empty()) throw InputError(source + ": " + problem);
  return m;
}

json modelToJson(const ModelTree& m) {
  auto name = [&m](int i) { return m.parts[static_cast<std::size_t>(i)]; };
  json j;
  j["name"] = m.name;
  if (!m.description.empty()) j["description"] = m.description;
  j["complete"] = m.complete;
  j["parts"] = m.parts;
  json edges = json::array();
  for (const ModelEdge& e : m.edges) {
    json je = {{"a", name(e.a)}, {"b", name(e.b)}};
    if (e.infinite)
      je["length"] = "inf";
    else
      je["length"] = e.length;
    if (e.thickness > 0) je["thickness"] = e.thickness;
    edges.push_back(je);
  }
  j["edges"] = edges;
  json cs = json::array();
  for (const CoordinateConstraint& c : m.coordinate_constraints) {
    json jc = {{"part", name(c.part)}, {"of", name(c.of)}};
    switch (c.direction) {
      case CoordinateConstraint::Direction::Up: jc["direction"] = "up"; break;
      case CoordinateConstraint::Direction::Down: jc["direction"] = "down"; break;
      case CoordinateConstraint::Direction::Explicit:
        jc["direction"] = detail::toJson(c.explicit_direction);
        break;
    }
    if (c.margin > 0) jc["margin"] = c.margin;
    cs.push_back(jc);
  }
  j["coordinate_constraints"] = cs;
  auto groups = [&](const std::vector<std::vector<int>>& gs) {
    json out = json::array();
    for (const auto& g : gs) {
      json jg = json::array();
      for (int p : g) jg.push_back(name(p));
      out.push_back(jg);
    }
    return out;
  };
  j["between_constraints"] = groups(m.between_constraints);
  if (m.between_rule == ModelTree::BetweenRule::Fan) j["between_rule"] = "fan";
  j["symmetric"] = groups(m.symmetric);
  if (!m.facing.empty()) j["facing"] = groups({m.facing})[0];
  if (m.chirality != Chirality::None) j["chirality"] = toString(m.chirality);
  if (m.drop_resting_ends) j["resting_ends"] = "drop";
  if (m.end_slenderness > 0.0) j["end_slenderness"] = m.end_slenderness;
  return j;
}

ModelTree readModelFile(const std::string& path) {
  return modelFromJson(readJsonFile(path), path);
}

ModelTree readModel(const std::string& name_or_path, const std::vector<std::string>& search_dirs) {
  return readModelFile(resolveModelPath(name_or_path, search_dirs));
}

void writeModel(const ModelTree& model, const std::string& path) {
  writeJsonFile(modelToJson(model), path);
}

ModelTree modelFromBvh(const Bvh& bvh, const std::string& name,
                       const std::vector<std::string>& drop) {
  const std::size_t n = bvh.joints.size();
  if (n == 0) throw InputError("BVH skeleton \"" + name + "\": it has no joints");
  std::vector<std::vector<int>> children(n);
  int root = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const int p = bvh.joints[i].parent;
    if (p < 0) {
      if (root >= 0)
        throw InputError("BVH skeleton \"" + name +
                         "\": several ROOT hierarchies; a model tree needs one");
      root = static_cast<int>(i);
    } else {
      children[static_cast<std::size_t>(p)].push_back(static_cast<int>(i));
    }
  }
  auto endName = [&](int j) {
    const BvhJoint& jt = bvh.joints[static_cast<std::size_t>(j)];
    std::string s = jt.name;
    // End sites carry "<parent>_end": name the part after the limb instead.
    if (jt.end_site && s.size() > 4 && s.compare(s.size() - 4, 4, "_end") == 0)
      s = s.substr(0, s.size() - 4);
    return s;
  };
  // Dropped ends: the branch from the end up to the nearest branching joint goes.
  std::vector<bool> alive(n, true);
  for (std::size_t j = 0; j < n; ++j) {
    if (!children[j].empty() || static_cast<int>(j) == root) continue;
    const std::string nm = endName(static_cast<int>(j));
    bool hit = false;
    for (const std::string& d : drop) hit |= !d.empty() && nm.find(d) != std::string::npos;
    if (!hit) continue;
    int x = static_cast<int>(j);
    while (x != root && children[static_cast<std::size_t>(bvh.joints[static_cast<std::size_t>(x)].parent)].size() == 1) {
      alive[static_cast<std::size_t>(x)] = false;
      x = bvh.joints[static_cast<std::size_t>(x)].parent;
    }
    if (x != root) alive[static_cast<std::size_t>(x)] = false;
  }
  std::vector<std::vector<int>> kids(n);
  for (std::size_t j = 0; j < n; ++j)
    for (int c : children[j])
      if (alive[static_cast<std::size_t>(c)]) kids[j].push_back(c);
  // Parts: the root, every end (joint without children), every branching joint.
  auto isPart = [&](int j) { return j == root || kids[static_cast<std::size_t>(j)].size() != 1; };
  ModelTree m;
  m.name = name;
  m.source = "bvh:" + name;
  std::map<int, int> part_of_joint;
  for (std::size_t i = 0; i < n; ++i)
    if (alive[i] && isPart(static_cast<int>(i))) {
      std::string s = endName(static_cast<int>(i));
      while (m.partIndex(s) >= 0) s += "_";
      part_of_joint[static_cast<int>(i)] = static_cast<int>(m.parts.size());
      m.parts.push_back(s);
    }
  // From each part, walk down each child chain to the next part, summing offsets.
  for (const auto& [joint, part] : part_of_joint) {
    for (int c : kids[static_cast<std::size_t>(joint)]) {
      double length = bvh.joints[static_cast<std::size_t>(c)].offset.norm();
      int j = c;
      while (!isPart(j)) {
        j = kids[static_cast<std::size_t>(j)].front();
        length += bvh.joints[static_cast<std::size_t>(j)].offset.norm();
      }
      m.edges.push_back({part, part_of_joint.at(j), length, false, 0.0});
    }
  }
  // Left/right pairs by name: "LeftHand"/"RightHand", "hand_l"/"hand_r", ...
  const std::vector<std::pair<std::string, std::string>> sides = {
      {"Left", "Right"}, {"left", "right"}, {"_l", "_r"}, {"_L", "_R"}, {"L_", "R_"}, {".L", ".R"}};
  std::vector<bool> grouped(m.parts.size(), false);
  for (std::size_t i = 0; i < m.parts.size(); ++i) {
    if (grouped[i]) continue;
    for (const auto& [l, r] : sides) {
      const std::size_t at = m.parts[i].find(l);
      if (at == std::string::npos) continue;
      std::string other = m.parts[i];
      other.replace(at, l.size(), r);
      const int j = m.partIndex(other);
      if (j >= 0 && !grouped[static_cast<std::size_t>(j)] && static_cast<std::size_t>(j) != i) {
        m.symmetric.push_back({static_cast<int>(i), j});
        grouped[i] = grouped[static_cast<std::size_t>(j)] = true;
        break;
      }
    }
  }
  const std::string problem = m.check();
  if (!problem.empty()) throw InputError("BVH skeleton \"" + name + "\": " + problem);
  return m;
}

}  // namespace topopose::io
