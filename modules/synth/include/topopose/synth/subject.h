/** \file subject.h
 * \brief Synthetic articulated subjects with ground truth: a human, a hand
 * and a quadruped made of capsules and ellipsoids, posed from joint angles
 * (presets or seeded random plausible poses).
 *
 * Units are metres. Human and quadruped: world up = +z, feet above z = 0.
 * The human faces -y, so its left ("_l") is +x. The quadruped faces +x, so
 * its left is +y. The hand: wrist at the origin, fingers towards +z, the
 * forearm along -z (it leaves the acquisition volume through its bottom),
 * the palm facing -y (fingers flex towards -y); a right hand has its thumb
 * on +x, a left hand is its mirror image (thumb on -x).
 *
 * Truth (FORMATS.md section 4, the model's part names): extremities are the
 * limb tips on the surface (top of the head, tip of the hand or foot,
 * fingertip, snout, tail tip); internal parts are junctions inside the body.
 *   human:     head, neck, pelvis, hand_l, hand_r, foot_l, foot_r
 *   hand:      palm, thumb, index, middle, ring, little, forearm (where the
 *              forearm axis leaves the default hand volume; not evaluated)
 *   quadruped: head, shoulders, hips, foot_fl, foot_fr, foot_hl, foot_hr, tail
 */
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace topopose::synth {

/** \brief The synthetic subjects, one per shipped model (human, hand,
 * quadruped). */
enum class SubjectKind { Human, Hand, Quadruped };

/** \brief "human" | "hand" | "quadruped" (nothing for anything else). */
std::optional<SubjectKind> subjectKindFromString(const std::string& name);
/** \brief "human", "hand" or "quadruped". */
const char* toString(SubjectKind kind);
/** \brief The truth part names a subject of that kind carries. */
std::vector<std::string> truthPartNames(SubjectKind kind);

/** \brief A capsule (segment a-b, radius) or an ellipsoid (centre, rotation
 * whose columns are the axes, radii along them), labelled with a body part. */
struct Primitive {
  /** \brief Which of the two shapes the primitive is. */
  enum class Type { Capsule, Ellipsoid };
  Type type = Type::Capsule;  ///< its shape (default capsule)
  std::string part;  ///< e.g. "forearm_l", "index_2", "torso"

  Eigen::Vector3d a = Eigen::Vector3d::Zero();  ///< capsule: segment start
  Eigen::Vector3d b = Eigen::Vector3d::Zero();  ///< capsule: segment end
  double radius = 0.0;                          ///< capsule radius

  Eigen::Vector3d centre = Eigen::Vector3d::Zero();              ///< ellipsoid centre
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();        ///< ellipsoid axes (columns)
  Eigen::Vector3d radii = Eigen::Vector3d::Ones();               ///< ellipsoid semi-axes

  /** \brief A capsule of `part`: segment a-b, `radius` (metres). */
  static Primitive capsule(const std::string& part, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b, double radius);
  /** \brief An ellipsoid of `part`: centre, axes (columns of rotation),
   * semi-axes radii (metres). */
  static Primitive ellipsoid(const std::string& part, const Eigen::Vector3d& centre,
                             const Eigen::Matrix3d& rotation, const Eigen::Vector3d& radii);

  /** \brief Exact inside test (boundary included). */
  bool contains(const Eigen::Vector3d& p) const;
  /** \brief First ray parameter t >= 0 at which origin + t * dir is inside
   * the primitive (0 when the origin is inside), nothing when the ray misses.
   * `dir` need not be unit length. */
  std::optional<double> intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;
  /** \brief Tight axis-aligned bounds. */
  Eigen::AlignedBox3d bounds() const;
  /** \brief The primitive moved by a rigid transform (a mirror is allowed too). */
  Primitive transformed(const Eigen::Affine3d& T) const;
};

/** \brief A posed subject: the union of its primitives, plus ground truth. */
struct Subject {
  SubjectKind kind = SubjectKind::Human;  ///< the kind of subject
  std::vector<Primitive> primitives;  ///< the shapes whose union is the subject
  /** \brief Model part name -> true position (FORMATS.md section 4). */
  std::map<std::string, Eigen::Vector3d> truth;

  /** \brief Exact inside test (union of the primitives). */
  bool contains(const Eigen::Vector3d& p) const;
  /** \brief First hit of a ray (see Primitive::intersect). */
  std::optional<double> intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;
  Eigen::AlignedBox3d bounds() const;  ///< tight axis-aligned bounds of the union
  /** \brief The subject (primitives and truth) moved by a rigid transform. */
  Subject transformed(const Eigen::Affine3d& T) const;
};

/** \brief How to pose a subject. */
struct PoseOptions {
  /** \brief "rest": A-pose human, open hand with spread fingers, standing
   * quadruped. "random": seeded, plausible joint angles around a spread pose
   * (limbs stay apart, fingers partly flexed towards the palm, a random turn
   * about the up axis). Human only, each turned about the up axis by the
   * seed when random_turn:
   *   "hand_on_hip": the left hand rests on the left hip, touching it, so
   *   the visual hull has a tunnel there;
   *   "hands_on_hips": both hands so (two tunnels);
   *   "arms_raised": both arms up and out above the head, the legs apart
   *   (an X-shaped tree: the hands above the head);
   *   "arms_crossed": forearms crossed in front of the chest, each hand on
   *   the other side of the body;
   *   "arms_along_body": arms hanging straight down against the torso (the
   *   hands below the pelvis, beside the thighs).
   * The last four also vary their angles by a few degrees (wrist targets by
   * about a centimetre) with the seed. */
  std::string preset = "random";
  /** \brief Hand only: "right" or "left" (chirality; a left hand is the mirror image). */
  std::string side = "right";
  /** \brief Hand, "random": finger flexion as a fraction of a full fist, drawn in [min, max]. */
  double flexion_min = 0.05;
  double flexion_max = 0.45;  ///< upper end of that range
  /** \brief Hand, "random": the fingers' spread as a fraction of the open
   * hand's, drawn in [min, max] (1, the default: open; 0: the fingers side
   * by side and touching, closed together). */
  double spread_min = 1.0;
  double spread_max = 1.0;  ///< upper end of that range
  /** \brief Hand, "random": the whole hand with its forearm tilted about a
   * random horizontal axis through the wrist by up to this many degrees
   * (0, the default: the forearm straight down; at most 90). With the turn
   * about the forearm, the hand may then point in any direction of a cone. */
  double tilt_max = 0.0;
  /** \brief "random": also turn the whole subject about the up axis. */
  bool random_turn = true;
};

/** \brief Every PoseOptions::preset name, "random" first. */
std::vector<std::string> posePresetNames();

/** \brief Builds and poses a subject. Throws InputError for an unknown
 * preset or side, or a human-only preset for a non-human. The same (kind,
 * pose, seed) always gives the same subject. */
Subject makeSubject(SubjectKind kind, const PoseOptions& pose, unsigned seed);

/** \brief An acquisition volume that contains every pose of makeSubject()
 * of that kind with margin (human: [-1.2,-1.2,0]..[1.2,1.2,2.2]); for the
 * hand it cuts the forearm (the fingers and palm are inside, the forearm
 * leaves through the bottom face z = min). */
Eigen::AlignedBox3d defaultVolume(SubjectKind kind);

}  // namespace topopose::synth
