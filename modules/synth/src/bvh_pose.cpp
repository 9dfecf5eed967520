// Forward kinematics of BVH skeletons, and subjects posed by BVH frames.
#include "topopose/synth/bvh_pose.h"

#include "topopose/common/error.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace topopose::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The joint name without a namespace prefix such as "mixamorig:".
std::string baseName(const std::string& name) {
  const auto colon = name.rfind(':');
  return lower(colon == std::string::npos ? name : name.substr(colon + 1));
}

bool has(const std::string& s, const char* word) { return s.find(word) != std::string::npos; }

bool isFinger(const std::string& n) {
  return has(n, "thumb") || has(n, "index") || has(n, "middle") || has(n, "ring") ||
         has(n, "pinky") || has(n, "little") || has(n, "finger");
}

// Side of a joint from its name: +1 left, -1 right, 0 neither.
int sideOf(const std::string& name) {
  const std::string n = baseName(name);
  if (has(n, "left")) return 1;
  if (has(n, "right")) return -1;
  if (n.rfind("l_", 0) == 0 || n.rfind("l.", 0) == 0 ||
      (n.size() > 2 && (n.compare(n.size() - 2, 2, "_l") == 0 || n.compare(n.size() - 2, 2, ".l") == 0)))
    return 1;
  if (n.rfind("r_", 0) == 0 || n.rfind("r.", 0) == 0 ||
      (n.size() > 2 && (n.compare(n.size() - 2, 2, "_r") == 0 || n.compare(n.size() - 2, 2, ".r") == 0)))
    return -1;
  return 0;
}

// Radius (metres, for a 1.75 m subject) of the bone from joint `parent` to
// joint `child`, from their names; negative: no primitive for that bone.
// `whole_body`: a human subject, seen at body scale: fingers are thickened
// (as if side by side in a mitten) so that the hand, whose truth is a
// fingertip, shows in a hull of 2 cm voxels; a hand subject keeps them thin.
double boneRadius(const std::string& parent_name, const std::string& child_name, double length,
                  bool whole_body) {
  const std::string p = baseName(parent_name), c = baseName(child_name);
  if (has(c, "eye") || has(p, "eye") || has(c, "jaw") || has(c, "tongue")) return -1;
  // CMU: one "Fingers" segment stands for all four fingers: as thick as the hand.
  if (has(p, "fingers")) return 0.016;
  if (isFinger(p)) return whole_body ? 0.014 : 0.0085;
  if (has(p, "hand") || has(p, "wrist")) return has(c, "thumb") ? 0.014 : 0.018;
  if (has(c, "shoulder") || has(c, "clavicle") || has(p, "shoulder") || has(p, "clavicle"))
    return 0.05;
  if (has(c, "upleg") || has(c, "thigh") || (has(c, "hip") && !has(p, "hip"))) return 0.08;
  // CMU: LHipJoint -> LeftHip is the side of the pelvis, LeftHip -> LeftKnee the thigh.
  if (has(p, "hipjoint")) return 0.09;
  if ((has(p, "hip") && !has(p, "hips")) || has(p, "femur")) return 0.07;
  if (has(c, "collar") || has(p, "collar")) return 0.05;
  if (has(c, "neck")) return 0.06;
  if (has(p, "head")) return 0.09;
  if (has(p, "neck")) return 0.055;
  if (has(p, "hips") || has(p, "pelvis") || has(p, "spine") || has(p, "chest") ||
      has(p, "root") || has(p, "torso") || has(p, "back") || has(p, "thorax") ||
      has(p, "abdomen"))
    return 0.13;
  if (has(p, "forearm") || has(p, "lowerarm") || has(p, "elbow") || has(p, "radius")) return 0.04;
  if (has(p, "arm") || has(p, "humerus")) return 0.048;
  if (has(p, "upleg") || has(p, "thigh")) return 0.07;
  if (has(p, "leg") || has(p, "shin") || has(p, "calf") || has(p, "knee") || has(p, "tibia"))
    return 0.05;
  if (has(p, "toe")) return 0.035;
  if (has(p, "foot") || has(p, "ankle")) return 0.045;
  return std::clamp(0.2 * length, 0.01, 0.06);
}

struct Skeleton {
  const io::Bvh& bvh;
  std::vector<std::vector<int>> children;
  std::vector<Eigen::Vector3d> rest;  // metres, z up
  double scale = 1.0;                 // file units -> metres
  double height = 0.0;                // rest height in metres
  std::vector<bool> leaf;             // no child bone of non-zero length

  explicit Skeleton(const io::Bvh& b) : bvh(b), children(b.joints.size()) {
    for (std::size_t j = 0; j < b.joints.size(); ++j)
      if (b.joints[j].parent >= 0) children[static_cast<std::size_t>(b.joints[j].parent)].push_back(static_cast<int>(j));
    const std::vector<Eigen::Vector3d> raw = bvhJointPositions(b, -1);
    double ymin = 0, ymax = 0;
    for (std::size_t j = 0; j < raw.size(); ++j) {
      ymin = j ? std::min(ymin, raw[j].y()) : raw[j].y();
      ymax = j ? std::max(ymax, raw[j].y()) : raw[j].y();
    }
    const double h = ymax - ymin;
    scale = h > 300 ? 0.001 : h > 20 ? 0.01 : 1.0;
    height = h * scale;
    rest = toWorld(raw);
    leaf.assign(b.joints.size(), true);
    for (std::size_t j = 0; j < b.joints.size(); ++j) {
      const int p = b.joints[j].parent;
      if (p >= 0 && (rest[j] - rest[static_cast<std::size_t>(p)]).norm() > 1e-6)
        leaf[static_cast<std::size_t>(p)] = false;
    }
  }
  // BVH is Y-up: (x, y, z) -> (x, -z, y), in metres.
  std::vector<Eigen::Vector3d> toWorld(const std::vector<Eigen::Vector3d>& raw) const {
    std::vector<Eigen::Vector3d> out;
    out.reserve(raw.size());
    for (const auto& p : raw) out.emplace_back(scale * p.x(), -scale * p.z(), scale * p.y());
    return out;
  }
  std::vector<Eigen::Vector3d> frame(int f) const { return toWorld(bvhJointPositions(bvh, f)); }
  std::string name(int j) const { return bvh.joints[static_cast<std::size_t>(j)].name; }

  bool isDescendant(int j, int of) const {
    for (int k = j; k >= 0; k = bvh.joints[static_cast<std::size_t>(k)].parent)
      if (k == of) return true;
    return false;
  }
  // The joint with the shortest name satisfying `pred` (end sites excluded).
  template <class Pred>
  int findJoint(Pred pred, const std::string& what) const {
    int best = -1;
    for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
      if (bvh.joints[j].end_site || !pred(static_cast<int>(j))) continue;
      if (best < 0 || bvh.joints[j].name.size() < name(best).size()) best = static_cast<int>(j);
    }
    if (best < 0) throw InputError("BVH skeleton: no joint for " + what);
    return best;
  }
  // The leaf under `j` (itself included) farthest from it at rest, among
  // those whose name passes `pred`.
  template <class Pred>
  int farthestTip(int j, Pred pred) const {
    int best = j;
    double bd = -1;
    for (std::size_t k = 0; k < bvh.joints.size(); ++k) {
      if (!leaf[k] || !isDescendant(static_cast<int>(k), j) || !pred(static_cast<int>(k))) continue;
      const double d = (rest[k] - rest[static_cast<std::size_t>(j)]).norm();
      if (d > bd) {
        bd = d;
        best = static_cast<int>(k);
      }
    }
    return best;
  }
};

// Capsules for the bones whose parent joint passes `use`; bones ending at a
// leaf are shortened by their radius so that the surface tip is the leaf.
void addBones(const Skeleton& sk, const std::vector<Eigen::Vector3d>& pos, double radius_scale,
              bool whole_body, const std::function<bool(int)>& use, std::vector<Primitive>& out) {
  for (std::size_t j = 0; j < sk.bvh.joints.size(); ++j) {
    const int p = sk.bvh.joints[j].parent;
    if (p < 0 || !use(p)) continue;
    const Eigen::Vector3d a = pos[static_cast<std::size_t>(p)], b = pos[j];
    const double len = (b - a).norm();
    if (len < 1e-6) continue;
    double r = boneRadius(sk.name(p), sk.name(static_cast<int>(j)), len, whole_body);
    if (r < 0) continue;
    r *= radius_scale;
    Eigen::Vector3d bb = b;
    if (sk.leaf[j]) bb = len > r ? b - r * (b - a) / len : a;
    out.push_back(Primitive::capsule(baseName(sk.name(p)), a, bb, r));
  }
}


// ------------------------------------------------------- joint roles --

// A joint name for comparison with the alias table: lower case, without a
// namespace prefix ("mixamorig:"), a 3ds Max "Bip01" prefix, or the
// separators _ . - and spaces (so "Hand_L", "hand.L" and "HandL" are one).
std::string normalised(const std::string& name) {
  std::string n;
  for (char c : baseName(name))
    if (c != '_' && c != '.' && c != '-' && c != ' ') n += c;
  for (const char* prefix : {"bip001", "bip01"}) {
    const std::size_t len = std::char_traits<char>::length(prefix);
    if (n.size() > len && n.compare(0, len, prefix) == 0) return n.substr(len);
  }
  return n;
}

struct RoleAliases {
  const char* role;
  const char* what;                // for error messages
  std::vector<const char*> names;  // in order of preference
};

// The documented alias table (bvhJointAliasHelp prints it). The model's
// neck is the junction between the shoulders: CMU's "Neck" is at the height
// of its shoulder joints, its "lowerneck" 8 cm below them, hence Neck first.
// A foot falls back on the ankle, then the toe: its truth is the farthest
// end below it anyway.
const std::vector<RoleAliases>& aliasTable() {
  static const std::vector<RoleAliases> table = {
      {"head", "the head", {"Head", "HeadTop_End", "HeadTop", "Head_End", "Head1"}},
      {"neck", "the neck", {"Neck", "Neck1", "Neck_01", "LowerNeck", "UpperNeck"}},
      {"pelvis", "the pelvis", {"Hips", "Pelvis", "Hip", "Root"}},
      {"hand_l", "the left hand",
       {"LeftHand", "LHand", "Hand_L", "Hand_Left", "LeftWrist", "LWrist", "Wrist_L"}},
      {"hand_r", "the right hand",
       {"RightHand", "RHand", "Hand_R", "Hand_Right", "RightWrist", "RWrist", "Wrist_R"}},
      {"foot_l", "the left foot",
       {"LeftFoot", "LFoot", "Foot_L", "Foot_Left", "LeftAnkle", "LAnkle", "Ankle_L",
        "LeftToeBase", "LeftToe", "LToes", "LToe", "Toe_L"}},
      {"foot_r", "the right foot",
       {"RightFoot", "RFoot", "Foot_R", "Foot_Right", "RightAnkle", "RAnkle", "Ankle_R",
        "RightToeBase", "RightToe", "RToes", "RToe", "Toe_R"}},
  };
  return table;
}

const RoleAliases& aliasesOf(const std::string& role) {
  for (const RoleAliases& r : aliasTable())
    if (role == r.role) return r;
  throw std::invalid_argument("unknown BVH joint role \"" + role + "\"");
}

// The older rule, for rigs outside the alias table: the shortest joint name
// containing the role's word, with a left/right mark for the limbs.
int legacyJoint(const io::Bvh& bvh, const std::string& role) {
  auto N = [&](std::size_t j) { return baseName(bvh.joints[j].name); };
  int best = -1;
  for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
    if (bvh.joints[j].end_site) continue;
    const std::string n = N(j);
    bool ok = false;
    if (role == "head") ok = has(n, "head") && !has(n, "end") && !has(n, "top");
    if (role == "neck") ok = has(n, "neck");
    if (role == "hand_l" || role == "hand_r")
      ok = sideOf(bvh.joints[j].name) == (role == "hand_l" ? 1 : -1) && has(n, "hand") &&
           !isFinger(n);
    if (role == "foot_l" || role == "foot_r")
      ok = sideOf(bvh.joints[j].name) == (role == "foot_l" ? 1 : -1) &&
           (has(n, "foot") || has(n, "ankle"));
    if (ok && (best < 0 || bvh.joints[j].name.size() <
                               bvh.joints[static_cast<std::size_t>(best)].name.size()))
      best = static_cast<int>(j);
  }
  return best;
}

std::string jointList(const io::Bvh& bvh) {
  std::string out;
  int n = 0;
  for (const io::BvhJoint& j : bvh.joints) {
    if (j.end_site) continue;
    if (++n > 60) return out + ", ...";
    out += (out.empty() ? "" : ", ") + j.name;
  }
  return out;
}

}  // namespace

std::vector<Eigen::Affine3d> bvhForwardKinematics(const io::Bvh& bvh, int frame) {
  if (frame < -1 || frame >= bvh.frame_count)
    throw std::out_of_range("BVH frame " + std::to_string(frame) + " out of range 0.." +
                            std::to_string(bvh.frame_count - 1));
  std::vector<Eigen::Affine3d> world(bvh.joints.size(), Eigen::Affine3d::Identity());
  for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
    const io::BvhJoint& jt = bvh.joints[j];
    Eigen::Vector3d trans = jt.offset;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    for (std::size_t c = 0; c < jt.channels.size(); ++c) {
      const double v = frame < 0 ? 0.0 : bvh.motion(frame, jt.channel_offset + static_cast<int>(c));
      const std::string& ch = jt.channels[c];
      const int axis = std::toupper(static_cast<unsigned char>(ch[0])) - 'X';
      if (axis < 0 || axis > 2) continue;
      if (lower(ch).find("position") != std::string::npos) {
        if (frame >= 0) trans[axis] = v;
      } else {
        R = R * Eigen::AngleAxisd(v * kPi / 180.0, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
      }
    }
    Eigen::Affine3d local = Eigen::Affine3d::Identity();
    local.translation() = trans;
    local.linear() = R;
    world[j] = jt.parent < 0 ? local : world[static_cast<std::size_t>(jt.parent)] * local;
  }
  return world;
}

std::vector<Eigen::Vector3d> bvhJointPositions(const io::Bvh& bvh, int frame) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& T : bvhForwardKinematics(bvh, frame)) out.push_back(T.translation());
  return out;
}

std::string bvhJointAliasHelp() {
  std::string out;
  for (const RoleAliases& r : aliasTable()) {
    std::string line = std::string("  ") + r.role + ":";
    line.resize(11, ' ');
    for (std::size_t i = 0; i < r.names.size(); ++i) {
      const std::string word = std::string(r.names[i]) + (i + 1 < r.names.size() ? "," : "");
      if (i > 0 && line.size() + 1 + word.size() > 84) {
        out += line + "\n";
        line = std::string(11, ' ') + word;
      } else {
        line += (i ? " " : "") + word;
      }
    }
    out += line + "\n";
  }
  return out;
}

int findBvhJoint(const io::Bvh& bvh, const std::string& role, const io::BvhJointMap& joint_map,
                 const std::string& map_source) {
  const RoleAliases& aliases = aliasesOf(role);
  const std::string src = map_source.empty() ? std::string("joint map") : map_source;
  if (const auto it = joint_map.find(role); it != joint_map.end()) {
    // The map's name exactly, else case-insensitively when that is unique.
    if (const int j = bvh.find(it->second); j >= 0) return j;
    int found = -1, count = 0;
    for (std::size_t j = 0; j < bvh.joints.size(); ++j)
      if (lower(bvh.joints[j].name) == lower(it->second)) {
        found = static_cast<int>(j);
        ++count;
      }
    if (count == 1) return found;
    throw InputError(src + ": joint map: key \"" + role + "\" (" + aliases.what +
                     "): no joint named \"" + it->second + "\" in the BVH skeleton" +
                     (count > 1 ? " (several differ only by case)" : "") +
                     "; expected one of its joints: " + jointList(bvh));
  }
  for (const char* alias : aliases.names) {
    const std::string want = normalised(alias);
    for (std::size_t j = 0; j < bvh.joints.size(); ++j)
      if (!bvh.joints[j].end_site && normalised(bvh.joints[j].name) == want)
        return static_cast<int>(j);
  }
  if (role == "pelvis") {
    for (std::size_t j = 0; j < bvh.joints.size(); ++j)
      if (bvh.joints[j].parent < 0) return static_cast<int>(j);
  } else if (const int j = legacyJoint(bvh, role); j >= 0) {
    return j;
  }
  std::string names;
  for (std::size_t i = 0; i < aliases.names.size(); ++i)
    names += (i ? ", " : "") + std::string(aliases.names[i]);
  throw InputError("BVH skeleton: no joint for " + std::string(aliases.what) + " (role \"" + role +
                   "\"): no joint is named " + names +
                   " (ignoring case, a \"prefix:\" and the separators _ . -), nor has a name "
                   "with the role's word and a left/right mark; name it in a joint map file "
                   "(--joint-map FILE with {\"" + role + "\": \"<joint name>\"})");
}

std::map<std::string, int> findBvhJoints(const io::Bvh& bvh, const io::BvhJointMap& joint_map,
                                         const std::string& map_source) {
  std::map<std::string, int> out;
  for (const std::string& role : io::bvhJointRoles())
    out[role] = findBvhJoint(bvh, role, joint_map, map_source);
  return out;
}

std::vector<int> bvhKeptFrames(int frame_count, int frame_step, int max_frames) {
  if (frame_step < 1)
    throw InputError("--frame-step " + std::to_string(frame_step) + ": expected at least 1");
  std::vector<int> out;
  for (int f = 0; f < frame_count; f += frame_step) {
    if (max_frames > 0 && static_cast<int>(out.size()) >= max_frames) break;
    out.push_back(f);
  }
  return out;
}

std::vector<Subject> subjectsFromBvh(SubjectKind kind, const io::Bvh& bvh, int max_frames,
                                     const std::string& side) {
  BvhPoseOptions o;
  o.max_frames = max_frames;
  o.side = side;
  return subjectsFromBvh(kind, bvh, o);
}

std::vector<Subject> subjectsFromBvh(SubjectKind kind, const io::Bvh& bvh,
                                     const BvhPoseOptions& o) {
  if (bvh.joints.empty()) throw InputError("BVH skeleton: no joints");
  if (bvh.frame_count < 1) throw InputError("BVH skeleton: no motion frames");
  if (kind == SubjectKind::Quadruped)
    throw InputError("--bvh: quadruped subjects from BVH files are not supported (human or hand)");
  const std::string& side = o.side;
  if (side != "right" && side != "left")
    throw InputError("hand side \"" + side + "\": expected right or left");
  const std::vector<int> frames = bvhKeptFrames(bvh.frame_count, o.frame_step, o.max_frames);
  const Skeleton sk(bvh);
  const double rscale = std::clamp(sk.height / 1.75, 0.5, 2.0);
  std::vector<Subject> out;
  auto N = [&](int j) { return baseName(sk.name(j)); };
  auto notEye = [&](int j) { return !has(N(j), "eye"); };
  auto role = [&](const std::string& r) { return findBvhJoint(bvh, r, o.joint_map, o.joint_map_source); };

  if (kind == SubjectKind::Human) {
    const int head_tip = sk.farthestTip(role("head"), notEye);
    const int neck = role("neck");
    const int pelvis = role("pelvis");
    const int hand_l = sk.farthestTip(role("hand_l"), [](int) { return true; });
    const int hand_r = sk.farthestTip(role("hand_r"), [](int) { return true; });
    const int foot_l = sk.farthestTip(role("foot_l"), [](int) { return true; });
    const int foot_r = sk.farthestTip(role("foot_r"), [](int) { return true; });
    for (const int f : frames) {
      const auto pos = sk.frame(f);
      auto P = [&](int j) { return pos[static_cast<std::size_t>(j)]; };
      Subject s;
      s.kind = kind;
      addBones(sk, pos, rscale, true, [](int) { return true; }, s.primitives);
      s.truth["head"] = P(head_tip);
      s.truth["neck"] = P(neck);
      s.truth["pelvis"] = P(pelvis);
      s.truth["hand_l"] = P(hand_l);
      s.truth["hand_r"] = P(hand_r);
      s.truth["foot_l"] = P(foot_l);
      s.truth["foot_r"] = P(foot_r);
      if (o.centre) {
        // Per frame: a walk travels metres (CMU 131: 1.7 - 3.3 m), so a
        // volume fixed over the take would be mostly empty; the rig follows
        // the subject instead. Height is kept (the floor stays at z = 0).
        Eigen::Affine3d T = Eigen::Affine3d::Identity();
        T.translation() = Eigen::Vector3d(-P(pelvis).x(), -P(pelvis).y(), 0.0);
        s = s.transformed(T);
      }
      out.push_back(std::move(s));
    }
    return out;
  }

  // Hand.
  const int hand = role(side == "left" ? "hand_l" : "hand_r");
  const int parent = bvh.joints[static_cast<std::size_t>(hand)].parent;
  if (parent < 0) throw InputError("BVH skeleton: the hand joint \"" + sk.name(hand) + "\" has no forearm (parent joint)");
  const char* const finger_words[5][2] = {{"thumb", "thumb"}, {"index", "index"}, {"middle", "middle"}, {"ring", "ring"}, {"pinky", "little"}};
  const char* const part_names[5] = {"thumb", "index", "middle", "ring", "little"};
  int base[5], tip[5];
  for (int k = 0; k < 5; ++k) {
    auto isK = [&](int j) { return sk.isDescendant(j, hand) && j != hand && (has(N(j), finger_words[k][0]) || has(N(j), finger_words[k][1])); };
    base[k] = sk.findJoint([&](int j) { return isK(j) && !isK(bvh.joints[static_cast<std::size_t>(j)].parent); }, std::string("the ") + part_names[k] + " of the " + side + " hand");
    tip[k] = sk.farthestTip(base[k], [](int) { return true; });
  }
  for (const int f : frames) {
    const auto pos = sk.frame(f);
    auto P = [&](int j) { return pos[static_cast<std::size_t>(j)]; };
    Subject s;
    s.kind = kind;
    addBones(sk, pos, 1.0, false, [&](int j) { return sk.isDescendant(j, hand); }, s.primitives);
    for (int k = 1; k < 4; ++k) s.primitives.push_back(Primitive::capsule("palm", P(base[k]), P(base[k + 1]), 0.014));
    const Eigen::Vector3d W = P(hand);
    const Eigen::Vector3d fore_dir = (P(parent) - W).normalized();
    s.primitives.push_back(Primitive::capsule("forearm", W + 0.40 * fore_dir, W, 0.026));
    for (int k = 0; k < 5; ++k) s.truth[part_names[k]] = P(tip[k]);
    s.truth["palm"] = 0.5 * W + 0.125 * (P(base[1]) + P(base[2]) + P(base[3]) + P(base[4]));
    // Into the hand frame of subject.h: wrist at 0, fingers +z, palm -y,
    // a right hand's thumb side +x (a left hand mirrored).
    const Eigen::Vector3d z = (P(base[2]) - W).normalized();
    Eigen::Vector3d x = (side == "left" ? 1.0 : -1.0) * (P(base[4]) - P(base[1]));
    x = (x - x.dot(z) * z).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Matrix3d R;
    R.col(0) = x;
    R.col(1) = y;
    R.col(2) = z;
    Eigen::Affine3d T = Eigen::Affine3d::Identity();
    T.linear() = R.transpose();
    T.translation() = -(R.transpose() * W);
    s = s.transformed(T);
    // Where the forearm axis leaves the default volume (not evaluated).
    const Eigen::AlignedBox3d vol = defaultVolume(SubjectKind::Hand);
    const Eigen::Vector3d d = T.linear() * fore_dir;
    double t_exit = 0.40;
    for (int i = 0; i < 3; ++i) {
      if (d[i] > 1e-12) t_exit = std::min(t_exit, (vol.max()[i]) / d[i]);
      if (d[i] < -1e-12) t_exit = std::min(t_exit, (vol.min()[i]) / d[i]);
    }
    s.truth["forearm"] = t_exit * d;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace topopose::synth
