// The three built-in synthetic subjects (human, hand, quadruped), posed from
// joint angles. Dimensions are those of an average adult / adult hand / a
// dog-sized quadruped, in metres; see subject.h for the axes.
#include "topopose/synth/subject.h"

#include "topopose/common/error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace topopose::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;
double rad(double deg) { return deg * kPi / 180.0; }

Eigen::Matrix3d rotX(double deg) { return Eigen::AngleAxisd(rad(deg), Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d rotY(double deg) { return Eigen::AngleAxisd(rad(deg), Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d rotZ(double deg) { return Eigen::AngleAxisd(rad(deg), Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

/** \brief `d` turned by `deg` towards the direction `towards` (about d x towards). */
Eigen::Vector3d bendTowards(const Eigen::Vector3d& d, const Eigen::Vector3d& towards, double deg,
                            const Eigen::Vector3d& fallback_axis) {
  Eigen::Vector3d k = d.cross(towards);
  if (k.norm() < 1e-9) k = d.cross(fallback_axis);
  k.normalize();
  return Eigen::AngleAxisd(rad(deg), k) * d;
}

/** \brief A small portable generator: the same seed gives the same subject on
 * every platform (std distributions are implementation-defined). */
class Rng {
 public:
  explicit Rng(unsigned seed) : state_(0x9E3779B97F4A7C15ull ^ (static_cast<std::uint64_t>(seed) * 0xD1B54A32D192ED03ull)) {}
  double uniform(double a, double b) { return a + (b - a) * unit(); }

 private:
  double unit() {
    // splitmix64
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
  }
  std::uint64_t state_;
};

/** \brief Moves the subject up so that its lowest point is at z = `floor`. */
void liftTo(Subject& s, double floor) {
  const double dz = floor - s.bounds().min().z();
  Eigen::Affine3d T = Eigen::Affine3d::Identity();
  T.translation() = Eigen::Vector3d(0, 0, dz);
  s = s.transformed(T);
}

Eigen::Affine3d turnAboutZ(double deg) {
  Eigen::Affine3d T = Eigen::Affine3d::Identity();
  T.linear() = rotZ(deg);
  return T;
}

// ---------------------------------------------------------------- human --

struct ArmPose {
  double abduction = 40, flexion = 0, elbow = 10;  // degrees
};
struct LegPose {
  double abduction = 9, flexion = 0, knee = 0;
};
// An arm placed by where its wrist goes (a two-bone inverse kinematics, the
// elbow towards `pole`) instead of by joint angles; body coordinates before
// the turn (the upper body must not lean).
struct ArmTarget {
  bool use = false;
  Eigen::Vector3d wrist = Eigen::Vector3d::Zero();
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();  // where the hand's axis ends
  Eigen::Vector3d pole = Eigen::Vector3d::UnitX();
};
struct HumanPose {
  ArmPose arm[2];  // [0] left, [1] right
  LegPose leg[2];
  double head_yaw = 0, head_pitch = 0, lean = 0, turn = 0;
  ArmTarget target[2];
};

// The left (side 0) or right hand resting on its hip, touching it, so that
// the visual hull has a tunnel there.
ArmTarget handOnHip(int side) {
  const double sx = side == 0 ? 1.0 : -1.0;
  ArmTarget t;
  t.use = true;
  t.wrist = Eigen::Vector3d(sx * 0.172, 0.0, 1.08);
  t.tip = Eigen::Vector3d(sx * 0.172, -0.03, 0.97);
  t.pole = Eigen::Vector3d(sx * 1.0, 0.3, 0.0);
  return t;
}

constexpr double kUpperArm = 0.29, kForearm = 0.26, kHand = 0.12, kHandR = 0.035;
constexpr double kThigh = 0.43, kShin = 0.42, kFoot = 0.15, kFootR = 0.04;

Subject buildHuman(const HumanPose& hp) {
  Subject s;
  s.kind = SubjectKind::Human;
  auto& P = s.primitives;
  const Eigen::Vector3d fwd(0, -1, 0), up(0, 0, 1);
  const Eigen::Vector3d pelvis(0, 0, 0.95);
  P.push_back(Primitive::ellipsoid("pelvis", pelvis, Eigen::Matrix3d::Identity(),
                                   Eigen::Vector3d(0.15, 0.10, 0.10)));
  s.truth["pelvis"] = Eigen::Vector3d(0, 0, 0.90);

  // Upper body: leaned forward/back about the pelvis.
  Eigen::Affine3d U = Eigen::Affine3d::Identity();
  U.translate(pelvis).rotate(rotX(-hp.lean)).translate(-pelvis);
  const Eigen::Matrix3d Ur = U.linear();
  P.push_back(Primitive::ellipsoid("torso", U * Eigen::Vector3d(0, 0, 1.22), Ur,
                                   Eigen::Vector3d(0.17, 0.11, 0.27)));
  P.push_back(Primitive::capsule("neck", U * Eigen::Vector3d(0, 0, 1.44),
                                 U * Eigen::Vector3d(0, 0, 1.56), 0.055));
  s.truth["neck"] = U * Eigen::Vector3d(0, 0, 1.42);
  const Eigen::Vector3d neck_top = U * Eigen::Vector3d(0, 0, 1.56);
  const Eigen::Matrix3d Rh = Ur * rotZ(hp.head_yaw) * rotX(-hp.head_pitch);
  const Eigen::Vector3d head_c = neck_top + Rh * Eigen::Vector3d(0, 0, 0.085);
  P.push_back(Primitive::ellipsoid("head", head_c, Rh, Eigen::Vector3d(0.085, 0.10, 0.105)));
  s.truth["head"] = head_c + Rh * Eigen::Vector3d(0, 0, 0.105);

  for (int side = 0; side < 2; ++side) {
    const double sx = side == 0 ? 1.0 : -1.0;  // the subject's left is +x
    const std::string suf = side == 0 ? "_l" : "_r";
    const ArmPose& a = hp.arm[side];
    const Eigen::Vector3d S = U * Eigen::Vector3d(sx * 0.19, 0, 1.42);
    P.push_back(Primitive::capsule("shoulder" + suf, U * Eigen::Vector3d(sx * 0.05, 0, 1.43), S,
                                   0.05));
    Eigen::Vector3d E, W, tip_dir;
    double hand_len = kHand;
    if (hp.target[side].use) {
      // The wrist where the target says (a hand on the hip: above the hip,
      // the hand pressed against its side); the elbow from a two-bone
      // inverse kinematics, towards the pole (out, for a hand on the hip).
      W = hp.target[side].wrist;
      const Eigen::Vector3d T = hp.target[side].tip;
      const Eigen::Vector3d u = (W - S).normalized();
      const double d = (W - S).norm();
      const double along = (kUpperArm * kUpperArm - kForearm * kForearm + d * d) / (2 * d);
      const double h = std::sqrt(std::max(0.0, kUpperArm * kUpperArm - along * along));
      Eigen::Vector3d pole = hp.target[side].pole;
      pole = (pole - pole.dot(u) * u).normalized();
      E = S + along * u + h * pole;
      tip_dir = (T - W).normalized();
      hand_len = (T - W).norm();
    } else {
      const Eigen::Vector3d d_up =
          (Ur * rotY(-sx * a.abduction) * rotX(-a.flexion) * Eigen::Vector3d(0, 0, -1)).normalized();
      E = S + kUpperArm * d_up;
      const Eigen::Vector3d d_fore = bendTowards(d_up, Ur * fwd, a.elbow, Ur * up);
      W = E + kForearm * d_fore;
      tip_dir = d_fore;
    }
    P.push_back(Primitive::capsule("upper_arm" + suf, S, E, 0.048));
    P.push_back(Primitive::capsule("forearm" + suf, E, W, 0.04));
    P.push_back(Primitive::capsule("hand" + suf, W, W + hand_len * tip_dir, kHandR));
    s.truth["hand" + suf] = W + (hand_len + kHandR) * tip_dir;

    const LegPose& l = hp.leg[side];
    const Eigen::Vector3d H(sx * 0.09, 0, 0.90);
    const Eigen::Vector3d d_thigh =
        (rotY(-sx * l.abduction) * rotX(-l.flexion) * Eigen::Vector3d(0, 0, -1)).normalized();
    const Eigen::Vector3d K = H + kThigh * d_thigh;
    const Eigen::Vector3d d_shin = bendTowards(d_thigh, -fwd, l.knee, up);
    const Eigen::Vector3d A = K + kShin * d_shin;
    const Eigen::Vector3d d_foot = (fwd - fwd.dot(d_shin) * d_shin).normalized();
    P.push_back(Primitive::capsule("thigh" + suf, H, K, 0.07));
    P.push_back(Primitive::capsule("shin" + suf, K, A, 0.05));
    P.push_back(Primitive::capsule("foot" + suf, A, A + kFoot * d_foot, kFootR));
    s.truth["foot" + suf] = A + (kFoot + kFootR) * d_foot;
  }
  s = s.transformed(turnAboutZ(hp.turn));
  liftTo(s, 0.06);
  return s;
}

HumanPose randomHumanPose(Rng& r, bool turn) {
  HumanPose hp;
  for (int side = 0; side < 2; ++side) {
    hp.arm[side].abduction = r.uniform(28, 110);
    hp.arm[side].flexion = r.uniform(-25, 35);
    hp.arm[side].elbow = r.uniform(0, 60);
    hp.leg[side].abduction = r.uniform(7, 22);
    hp.leg[side].flexion = r.uniform(-20, 30);
    hp.leg[side].knee = r.uniform(0, 45);
  }
  hp.head_yaw = r.uniform(-35, 35);
  hp.head_pitch = r.uniform(-20, 20);
  hp.lean = r.uniform(-8, 12);
  hp.turn = turn ? r.uniform(0, 360) : 0.0;
  return hp;
}

// The human presets besides rest and random. The seed turns the subject
// about the up axis (as for hand_on_hip) and varies the angles by a few
// degrees (wrist targets by a centimetre), so that K frames of a preset
// differ a little; the pose stays what its name says.
HumanPose presetHumanPose(const std::string& preset, Rng& r, bool turn) {
  HumanPose hp;
  auto jitter = [&](double v, double by) { return v + r.uniform(-by, by); };
  // Draws in a fixed order (the order of a constructor's arguments is not).
  auto jitter3 = [&](double by) {
    const double x = r.uniform(-by, by);
    const double y = r.uniform(-by, by);
    const double z = r.uniform(-by, by);
    return Eigen::Vector3d(x, y, z);
  };
  // Both arms and legs at (mean, spread) angles, in degrees.
  struct Spread {
    double mean, by;
  };
  auto limbs = [&](Spread abduction, Spread flexion, Spread elbow, Spread legs) {
    for (int side = 0; side < 2; ++side) {
      hp.arm[side].abduction = jitter(abduction.mean, abduction.by);
      hp.arm[side].flexion = jitter(flexion.mean, flexion.by);
      hp.arm[side].elbow = jitter(elbow.mean, elbow.by);
      hp.leg[side].abduction = jitter(legs.mean, legs.by);
    }
  };
  if (preset == "hand_on_hip") {
    hp.target[0] = handOnHip(0);
  } else if (preset == "hands_on_hips") {
    hp.target[0] = handOnHip(0);
    hp.target[1] = handOnHip(1);
    for (ArmTarget& t : hp.target) {
      const double dy = r.uniform(-0.01, 0.01);
      const double dz = r.uniform(-0.01, 0.01);
      const Eigen::Vector3d d(0, dy, dz);
      t.wrist += d;
      t.tip += d;
    }
  } else if (preset == "arms_raised") {
    // Both arms up and out, above the head, the legs apart: an X.
    limbs({150, 4}, {5, 3}, {6, 4}, {16, 2});
  } else if (preset == "arms_along_body") {
    // Arms hanging straight down, against the sides of the torso.
    limbs({3, 1.5}, {0, 2}, {3, 2}, {7, 1.5});
  } else if (preset == "arms_crossed") {
    // Forearms crossed in front of the chest, the left one below and in
    // front of the right one, each hand towards the other arm; the elbows
    // out and down.
    for (int side = 0; side < 2; ++side) {
      const double sx = side == 0 ? 1.0 : -1.0;
      ArmTarget& t = hp.target[side];
      t.use = true;
      t.wrist = side == 0 ? Eigen::Vector3d(-0.10, -0.26, 1.16) : Eigen::Vector3d(0.10, -0.22, 1.24);
      t.wrist += jitter3(0.01);
      const Eigen::Vector3d along = Eigen::Vector3d(-sx * 0.85, 0.45, 0.08).normalized();
      t.tip = t.wrist + kHand * along;
      t.pole = Eigen::Vector3d(sx * 0.8, 0.3, -1.0);
    }
  }
  if (preset != "hand_on_hip") {  // hand_on_hip draws only its turn, as it always did
    hp.head_yaw = jitter(0, 4);
    hp.head_pitch = jitter(0, 3);
  }
  hp.turn = turn ? r.uniform(0, 360) : 0.0;
  return hp;
}

// ----------------------------------------------------------------- hand --

struct FingerDef {
  const char* name;
  Eigen::Vector3d base;  // MCP joint (right hand)
  double spread;         // degrees towards +x (the thumb side)
  double len[3];
  double scale;          // of the phalanx radii
};

const FingerDef kFingers[4] = {
    {"index", {0.031, 0.0, 0.092}, 15.0, {0.040, 0.024, 0.019}, 1.0},
    {"middle", {0.010, 0.0, 0.096}, 1.0, {0.045, 0.028, 0.020}, 1.03},
    {"ring", {-0.010, 0.0, 0.091}, -13.0, {0.042, 0.026, 0.019}, 0.97},
    {"little", {-0.029, 0.0, 0.083}, -27.0, {0.033, 0.019, 0.017}, 0.88},
};
constexpr double kPhalanxR[3] = {0.0085, 0.0078, 0.0072};

struct HandPose {
  double flex[5][3] = {};          // degrees per joint; [0] thumb, then index..little
  double spread_jitter[4] = {};
  double wrist_flex = 0, wrist_dev = 0, turn = 0;
  double spread = 1;  // of the open hand's finger spread (0: side by side)
  double tilt = 0;    // degrees, about the horizontal axis at tilt_axis degrees from +x
  double tilt_axis = 0;
};

// The fingers' bases are about 2 cm apart across the hand and up to 8 mm
// apart along it, their proximal phalanges 1.6-1.7 cm wide: closed together
// (spread 0), the bases move to 0.7 of their spacing across about the
// hand's middle, and each finger touches its neighbours.
constexpr double kHandMiddleX = 0.001;

Subject buildRightHand(const HandPose& hp) {
  Subject s;
  s.kind = SubjectKind::Hand;
  auto& P = s.primitives;
  // Palm and fingers turn with the wrist (flexion about x, deviation about
  // y); the forearm stays along -z, so it always leaves through the bottom.
  const Eigen::Matrix3d Rw = rotX(hp.wrist_flex) * rotY(hp.wrist_dev);
  P.push_back(Primitive::capsule("forearm", Eigen::Vector3d(0, 0, -0.40),
                                 Eigen::Vector3d(0, 0, -0.005), 0.026));
  P.push_back(Primitive::ellipsoid("palm", Rw * Eigen::Vector3d(0, 0, 0.048), Rw,
                                   Eigen::Vector3d(0.044, 0.016, 0.052)));
  s.truth["palm"] = Rw * Eigen::Vector3d(0, 0, 0.05);
  s.truth["forearm"] = Eigen::Vector3d(0, 0, defaultVolume(SubjectKind::Hand).min().z());

  for (int f = 0; f < 4; ++f) {
    const FingerDef& fd = kFingers[f];
    Eigen::Matrix3d R = Rw * rotY(fd.spread + hp.spread_jitter[f]);
    Eigen::Vector3d base = fd.base;
    if (hp.spread != 1) {  // (an open hand's numbers stay bit for bit what they were)
      R = Rw * rotY(hp.spread * (fd.spread + hp.spread_jitter[f]));
      base.x() = kHandMiddleX + (base.x() - kHandMiddleX) * (0.7 + 0.3 * hp.spread);
    }
    Eigen::Vector3d p = Rw * base;
    for (int j = 0; j < 3; ++j) {
      R = R * rotX(hp.flex[f + 1][j]);  // flexion towards -y, the palm side
      const Eigen::Vector3d d = R * Eigen::Vector3d::UnitZ();
      const double r = kPhalanxR[j] * fd.scale;
      P.push_back(Primitive::capsule(std::string(fd.name) + "_" + std::to_string(j + 1), p,
                                     p + fd.len[j] * d, r));
      p += fd.len[j] * d;
      if (j == 2) s.truth[fd.name] = p + r * d;
    }
  }
  // Thumb: metacarpal from the base of the palm, out towards +x and the palm
  // side; flexion turns it across the palm (towards -x and -y).
  {
    const double len[3] = {0.040, 0.030, 0.026};
    const double rr[3] = {0.011, 0.0092, 0.0085};
    Eigen::Vector3d d = (Rw * Eigen::Vector3d(0.72, -0.30, 0.62)).normalized();
    const Eigen::Vector3d across = (Rw * Eigen::Vector3d(-0.6, -0.8, 0.1)).normalized();
    Eigen::Vector3d p = Rw * Eigen::Vector3d(0.020, -0.006, 0.014);
    for (int j = 0; j < 3; ++j) {
      d = bendTowards(d, across, hp.flex[0][j], Rw * Eigen::Vector3d::UnitY());
      P.push_back(Primitive::capsule("thumb_" + std::to_string(j + 1), p, p + len[j] * d, rr[j]));
      p += len[j] * d;
      if (j == 2) s.truth["thumb"] = p + rr[j] * d;
    }
  }
  s = s.transformed(turnAboutZ(hp.turn));
  if (hp.tilt != 0) {
    const Eigen::Vector3d axis(std::cos(rad(hp.tilt_axis)), std::sin(rad(hp.tilt_axis)), 0);
    Eigen::Affine3d T = Eigen::Affine3d::Identity();
    T.linear() = Eigen::AngleAxisd(rad(hp.tilt), axis).toRotationMatrix();
    s = s.transformed(T);  // about the wrist, the origin
  }
  return s;
}

HandPose randomHandPose(Rng& r, const PoseOptions& o) {
  HandPose hp;
  const double lo = std::clamp(o.flexion_min, 0.0, 1.0), hi = std::clamp(o.flexion_max, lo, 1.0);
  // Full fist, per joint (MCP, PIP, DIP): published ranges of motion are
  // about 90, 100 and 80 degrees; stay a little inside them.
  const double full[3] = {80, 95, 70};
  const double thumb_full[3] = {25, 40, 50};
  for (int f = 0; f < 5; ++f) {
    const double k = r.uniform(lo, hi);
    for (int j = 0; j < 3; ++j) {
      const double jitter = r.uniform(0.85, 1.15);
      hp.flex[f][j] = std::min(1.0, k * jitter) * (f == 0 ? thumb_full[j] : full[j]);
    }
  }
  for (double& sj : hp.spread_jitter) sj = r.uniform(-2, 2);
  hp.wrist_flex = r.uniform(-12, 18);
  hp.wrist_dev = r.uniform(-10, 10);
  hp.turn = o.random_turn ? r.uniform(0, 360) : 0.0;
  // Drawn last, and only when asked for, so that the default poses of a
  // seed stay what they were.
  if (o.spread_min != 1 || o.spread_max != 1) hp.spread = r.uniform(o.spread_min, o.spread_max);
  if (o.tilt_max > 0) {
    hp.tilt_axis = r.uniform(0, 360);
    hp.tilt = r.uniform(0, std::min(o.tilt_max, 90.0));
  }
  return hp;
}

// ------------------------------------------------------------ quadruped --

struct QuadPose {
  double abduction[4] = {5, 5, 5, 5};  // fl, fr, hl, hr
  double swing[4] = {0, 0, 0, 0};      // + forward
  double bend[4] = {5, 5, 5, 5};
  double head_yaw = 0, head_pitch = 0, tail_up = 20, tail_side = 0, turn = 0;
};

Subject buildQuadruped(const QuadPose& qp) {
  Subject s;
  s.kind = SubjectKind::Quadruped;
  auto& P = s.primitives;
  P.push_back(Primitive::ellipsoid("body", Eigen::Vector3d(0, 0, 0.62), Eigen::Matrix3d::Identity(),
                                   Eigen::Vector3d(0.45, 0.15, 0.16)));
  s.truth["shoulders"] = Eigen::Vector3d(0.30, 0, 0.62);
  s.truth["hips"] = Eigen::Vector3d(-0.32, 0, 0.62);
  const char* names[4] = {"fl", "fr", "hl", "hr"};
  for (int i = 0; i < 4; ++i) {
    const bool front = i < 2;
    const double sy = (i % 2 == 0) ? 1.0 : -1.0;  // the subject's left is +y
    const Eigen::Vector3d top(front ? 0.30 : -0.32, sy * 0.09, 0.56);
    const Eigen::Vector3d d1 =
        (rotX(sy * qp.abduction[i]) * rotY(-qp.swing[i]) * Eigen::Vector3d(0, 0, -1)).normalized();
    const Eigen::Vector3d knee = top + 0.27 * d1;
    // Front legs bend backwards at the carpus, hind legs forwards at the hock.
    const Eigen::Vector3d d2 = bendTowards(d1, Eigen::Vector3d(front ? -1 : 1, 0, 0), qp.bend[i],
                                           Eigen::Vector3d::UnitY());
    const Eigen::Vector3d foot = knee + 0.27 * d2;
    P.push_back(Primitive::capsule(std::string("upper_leg_") + names[i], top, knee, 0.05));
    P.push_back(Primitive::capsule(std::string("lower_leg_") + names[i], knee, foot, 0.04));
    s.truth[std::string("foot_") + names[i]] = foot + 0.04 * d2;
  }
  const Eigen::Vector3d n0(0.38, 0, 0.68), n1(0.58, 0, 0.92);
  P.push_back(Primitive::capsule("neck", n0, n1, 0.065));
  const Eigen::Vector3d h =
      (rotZ(qp.head_yaw) * rotY(qp.head_pitch) * Eigen::Vector3d(1, 0, -0.35)).normalized();
  const Eigen::Vector3d hc = n1 + 0.10 * h;
  Eigen::Matrix3d Rh;
  Rh.col(0) = h;
  Rh.col(1) = Eigen::Vector3d::UnitZ().cross(h).normalized();
  Rh.col(2) = h.cross(Rh.col(1));
  P.push_back(Primitive::ellipsoid("head", hc, Rh, Eigen::Vector3d(0.15, 0.065, 0.075)));
  s.truth["head"] = hc + 0.15 * h;
  const Eigen::Vector3d t0(-0.43, 0, 0.68);
  const Eigen::Vector3d td1 =
      (rotZ(qp.tail_side) * rotY(-qp.tail_up) * Eigen::Vector3d(-1, 0, 0)).normalized();
  const Eigen::Vector3d t1 = t0 + 0.22 * td1;
  const Eigen::Vector3d td2 = bendTowards(td1, Eigen::Vector3d(0, 0, -1), 45, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d t2 = t1 + 0.22 * td2;
  P.push_back(Primitive::capsule("tail_1", t0, t1, 0.045));
  P.push_back(Primitive::capsule("tail_2", t1, t2, 0.038));
  s.truth["tail"] = t2 + 0.038 * td2;
  s = s.transformed(turnAboutZ(qp.turn));
  liftTo(s, 0.06);
  return s;
}

QuadPose randomQuadPose(Rng& r, bool turn) {
  QuadPose qp;
  for (int i = 0; i < 4; ++i) {
    qp.abduction[i] = r.uniform(4, 14);
    qp.swing[i] = r.uniform(-22, 22);
    qp.bend[i] = r.uniform(0, 35);
  }
  qp.head_yaw = r.uniform(-30, 30);
  qp.head_pitch = r.uniform(-20, 25);
  qp.tail_up = r.uniform(-10, 45);
  qp.tail_side = r.uniform(-30, 30);
  qp.turn = turn ? r.uniform(0, 360) : 0.0;
  return qp;
}

}  // namespace

std::optional<SubjectKind> subjectKindFromString(const std::string& name) {
  if (name == "human") return SubjectKind::Human;
  if (name == "hand") return SubjectKind::Hand;
  if (name == "quadruped") return SubjectKind::Quadruped;
  return std::nullopt;
}

const char* toString(SubjectKind kind) {
  switch (kind) {
    case SubjectKind::Human: return "human";
    case SubjectKind::Hand: return "hand";
    case SubjectKind::Quadruped: return "quadruped";
  }
  return "?";
}

std::vector<std::string> truthPartNames(SubjectKind kind) {
  switch (kind) {
    case SubjectKind::Human: return {"head", "neck", "pelvis", "hand_l", "hand_r", "foot_l", "foot_r"};
    case SubjectKind::Hand: return {"palm", "thumb", "index", "middle", "ring", "little", "forearm"};
    case SubjectKind::Quadruped:
      return {"head", "shoulders", "hips", "foot_fl", "foot_fr", "foot_hl", "foot_hr", "tail"};
  }
  return {};
}

Eigen::AlignedBox3d defaultVolume(SubjectKind kind) {
  switch (kind) {
    case SubjectKind::Human:
      return Eigen::AlignedBox3d(Eigen::Vector3d(-1.2, -1.2, 0.0), Eigen::Vector3d(1.2, 1.2, 2.2));
    case SubjectKind::Hand:
      return Eigen::AlignedBox3d(Eigen::Vector3d(-0.16, -0.16, -0.06),
                                 Eigen::Vector3d(0.16, 0.16, 0.25));
    case SubjectKind::Quadruped:
      return Eigen::AlignedBox3d(Eigen::Vector3d(-1.1, -1.1, 0.0), Eigen::Vector3d(1.1, 1.1, 1.5));
  }
  return {};
}

std::vector<std::string> posePresetNames() {
  return {"random", "rest", "hand_on_hip", "arms_raised", "arms_crossed", "hands_on_hips",
          "arms_along_body"};
}

Subject makeSubject(SubjectKind kind, const PoseOptions& pose, unsigned seed) {
  const std::string& preset = pose.preset;
  const std::vector<std::string> presets = posePresetNames();
  if (std::find(presets.begin(), presets.end(), preset) == presets.end()) {
    std::string list;
    for (std::size_t i = 0; i < presets.size(); ++i)
      list += (i == 0 ? "" : i + 1 == presets.size() ? " or " : ", ") + presets[i];
    throw InputError("pose preset \"" + preset + "\": expected " + list);
  }
  if (pose.side != "right" && pose.side != "left")
    throw InputError("hand side \"" + pose.side + "\": expected right or left");
  if (preset != "rest" && preset != "random" && kind != SubjectKind::Human)
    throw InputError("pose preset \"" + preset + "\" is for the human model only");
  Rng rng(seed);
  switch (kind) {
    case SubjectKind::Human: {
      HumanPose hp;
      if (preset == "random") hp = randomHumanPose(rng, pose.random_turn);
      if (preset != "random" && preset != "rest")
        hp = presetHumanPose(preset, rng, pose.random_turn);
      return buildHuman(hp);
    }
    case SubjectKind::Hand: {
      HandPose hp;
      if (preset == "random") {
        hp = randomHandPose(rng, pose);
      } else {
        for (int f = 0; f < 5; ++f) hp.flex[f][0] = hp.flex[f][1] = hp.flex[f][2] = 5.0;
      }
      Subject s = buildRightHand(hp);
      if (pose.side == "left") {
        Eigen::Affine3d M = Eigen::Affine3d::Identity();
        M.linear() = Eigen::Vector3d(-1, 1, 1).asDiagonal();
        s = s.transformed(M);
      }
      return s;
    }
    case SubjectKind::Quadruped: {
      QuadPose qp;
      if (preset == "random") qp = randomQuadPose(rng, pose.random_turn);
      return buildQuadruped(qp);
    }
  }
  return {};
}

}  // namespace topopose::synth
