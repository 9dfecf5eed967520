/** \file model.h
 * \brief The model tree (FORMATS.md section 5): named parts joined by edges
 * of relative length (or infinite, for a limb that leaves the acquisition
 * space), with coordinate constraints, between constraints, symmetric
 * groups and an optional chirality. Read by io (model_io.h), used by the
 * matching stage.
 */
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace topopose {

/** \brief One edge of a model tree between two parts (indices into parts). */
struct ModelEdge {
  int a = 0;  ///< first part (index into ModelTree::parts)
  int b = 0;  ///< second part (index into ModelTree::parts)
  double length = 0.0;    ///< relative length (normalised at match time)
  bool infinite = false;  ///< "length": "inf" (an incomplete model's open limb)
  /** \brief Relative thickness of the limb (optional "thickness" key;
   * 0: unknown): compared with the data edge's hull radius, both scaled to
   * their tree's length-weighted mean (ALGORITHMS.md section 4). */
  double thickness = 0.0;
};

/** \brief dot(pos(part) - pos(of), d) > 0, d = world up, its opposite, or explicit. */
struct CoordinateConstraint {
  /** \brief How d is chosen: world up, its opposite, or explicit_direction. */
  enum class Direction { Up, Down, Explicit };
  int part = 0;  ///< the part that must lie along d (index into parts)
  int of = 0;  ///< the reference part (index into parts)
  Direction direction = Direction::Up;  ///< how d is chosen
  Eigen::Vector3d explicit_direction = Eigen::Vector3d::UnitZ();  ///< when Explicit
  /** \brief The constraint holds only when the displacement along d exceeds
   * margin x the expected length of the model path between the two parts
   * (its share of the model's length times the data tree's total length):
   * a contracted, zero-length path has no direction (optional "margin"). */
  double margin = 0.0;

  /** \brief The world direction d for a given world up. */
  Eigen::Vector3d resolve(const Eigen::Vector3d& up) const {
    switch (direction) {
      case Direction::Up: return up;
      case Direction::Down: return -up;
      case Direction::Explicit: return explicit_direction;
    }
    return up;
  }
};

/** \brief Which hand a hand model is (so a labelling and its mirror differ). */
enum class Chirality { None, Left, Right };

/** \brief "left", "right" ("" for None). */
const char* toString(Chirality c);
/** \brief Inverse of toString(Chirality); nothing for an unknown name. */
std::optional<Chirality> chiralityFromString(const std::string& name);

/** \brief A model tree: the parts are its vertices (indices 0..n-1). */
struct ModelTree {
  std::string name;  ///< model name ("human", "hand", ...)
  std::string description;  ///< one paragraph for a person (optional "description" key)
  bool complete = true;  ///< false: the model has an infinite limb (hand + forearm)
  std::vector<std::string> parts;  ///< part names; the index is the vertex id
  std::vector<ModelEdge> edges;  ///< the tree edges between parts
  std::vector<CoordinateConstraint> coordinate_constraints;  ///< constraints checked on each labelling (ALGORITHMS.md section 4)
  /** \brief Ordered chains m0..mn (part indices): each inner mi lies strictly
   * inside the ball of diameter P(mi-1) P(mi+1). */
  std::vector<std::vector<int>> between_constraints;
  /** \brief How a between chain is tested. Ball: the rule above, where the
   * branches leave the tree. Fan: the first part is the branch whose base
   * is nearest the root (the infinite limb) and thickest, by rank; the
   * others hold the ball rule among themselves, from the end nearest the
   * first (the hand: the thumb, then the fingers from the index). */
  enum class BetweenRule { Ball, Fan };
  BetweenRule between_rule = BetweenRule::Ball;  ///< how between_constraints are tested (default Ball)
  /** \brief Groups of parts that shape cannot tell apart (left/right). */
  std::vector<std::vector<int>> symmetric;
  /** \brief Parts whose tip points where the subject faces, seen from the
   * end of their skeleton limb (a person's feet: the toes point forward);
   * the sequence pass reads the subject's left from them. */
  std::vector<int> facing;
  Chirality chirality = Chirality::None;  ///< which hand a hand model is (None: not a hand)
  /** \brief The model's default for an extremity on a capped cut end (the
   * limb rests on the body: where it ends is unknown): reported missing
   * (true, `"resting_ends": "drop"`: the hand, whose fingers curl onto
   * the palm) or labelled there (false, the default: a person's hand on
   * the hip). matching::MatchingParameters::resting_ends may override it. */
  bool drop_resting_ends = false;
  /** \brief Labels must survive the removal of stubby end branches (`"end_slenderness": S`):
   * an extremity that the tree without its end branches shorter than S
   * times their mean radius puts elsewhere, or nowhere, is reported missing
   * (docs/ALGORITHMS.md section 5; the built-in hand: 5, whose fingers are
   * slender and whose hull grows knobs and ridges). 0 (the default): no check. */
  double end_slenderness = 0.0;
  std::string source;  ///< file it was read from, or "built-in"/"bvh:<file>"

  /** \brief Index of a part by name, -1 when there is none. */
  int partIndex(const std::string& part) const;
  /** \brief Number of edges at each part. */
  std::vector<int> degrees() const;
  /** \brief True when the edges join all parts without a cycle. */
  bool isTree() const;
  /** \brief "" when the model is consistent, else the first problem found
   * (duplicate part, bad index, not a tree, negative length, ...). */
  std::string check() const;
};

}  // namespace topopose
