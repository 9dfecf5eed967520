/** \file tree_matching_registration.h
 * \brief The matching stage (ALGORITHMS.md sections 4 and 5): a data tree
 * in, labelled 3D parts out. A PCL-style stage: setModel, setInputTree,
 * parameters, align(FrameResult&).
 *
 * What align() does, step by step (the alignment, the threshold, between
 * constraints, symmetric groups, stubs, confidence, where parts are put, and
 * the palm side of a hand), is in docs/ALGORITHMS.md section 5, "What
 * align() does".
 */
#pragma once

#include "topopose/common/model.h"
#include "topopose/common/result.h"
#include "topopose/common/tree.h"
#include "topopose/matching/homeomorphic_alignment.h"

#include <Eigen/Core>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace topopose::matching {

/** \brief FrameResult::labellings holds at most this many (the frame's
 * own and the best alternatives its confidences were measured against). */
constexpr std::size_t kMaxLabellings = 8;

/** \brief What becomes of an extremity on a capped cut end
 * (MatchingParameters::resting_ends). */
enum class RestingEnds {
  Model,  ///< the model's choice (ModelTree::drop_resting_ends)
  Keep,   ///< labelled there
  Drop    ///< reported missing
};

/** \brief Parameters of the matching stage. */
struct MatchingParameters {
  double threshold = 2.0;  ///< T_d on the normalised distance (the paper uses 0.4 and 2.0)
  /** \brief T_c: a frame that would be matched (every extremity labelled)
   * at a distance above this is too unlike the model to trust: it is
   * aborted (distance_above_threshold). Such labellings of real motion from
   * few views were mostly wrong (docs/ALGORITHMS.md section 7). At or above
   * `threshold`: off (the paper's rule). */
  double complete_threshold = 0.7;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  ///< world up for the coordinate constraints (default +z)
  Chirality chirality = Chirality::None;  ///< None: the model's
  bool coordinate_constraints = true;  ///< apply the model's coordinate constraints (default true)
  bool between_constraints = true;  ///< apply the model's between constraints (default true)
  bool keep_best_when_unsatisfiable = false;  ///< constraints unsatisfiable: report the unconstrained optimum instead of aborting (default false)
  double between_tolerance = 0.3;  ///< extra normalised cost a constrained order may have
  double base_fraction = 0.2;      ///< where a branch "leaves the palm", along its first edge
  double palm_side_min = 0.1;      ///< bend of the fingers off the hand axis / their length below which the palm side is unknown
  /** \brief Model extremities only on data endings, none deleted (false:
   * the paper's alignment, which may put a hand on a junction). */
  bool extremities_on_endings = true;
  /** \brief When no alignment keeps every extremity, report the best one
   * that keeps some as `partial` (false: abort). */
  bool allow_partial = true;
  /** \brief lambda of the thickness term (0: the paper's cost; 0.5 chosen
   * on the bench, docs/ALGORITHMS.md section 7). Used only when both trees
   * carry thicknesses (data trees built with their hull). */
  double thickness_weight = 0.5;
  bool confidence = true;         ///< compute the confidences (one more alignment per part)
  /** \brief An extremity whose matched data limb (the branch from its
   * junction, plus the tip beyond the branch's end) has less than this share
   * of the data tree's length, relative to its model limb's share of the
   * model's, is a stub (an elbow, a hand merged with the hip where an arm
   * lies along the body): it is reported missing, and the frame partial (0:
   * off; the default is measured in docs/ALGORITHMS.md section 7). */
  double min_limb_ratio = 0.65;
  /** \brief An extremity on a cut end whose tip was capped (the hull goes on
   * past it: the limb rests on the body, TreeVertex::tip_capped) is reported
   * missing, and the frame partial (Drop), or labelled there (Keep); by
   * default the model says (dropsRestingEnds(): the built-in hand drops,
   * the human and quadruped keep; docs/ALGORITHMS.md sections 5 and 7). */
  RestingEnds resting_ends = RestingEnds::Model;
  double min_confidence = 0.0;    ///< a frame less confident aborts as `ambiguous`
  /** \brief An extremity less confident than this is not reported: it is
   * missing and the frame partial (`... ambiguous` in the message). Off (0)
   * by default: on the bench it trades right labels of real scans for
   * fewer wrong ones on real motion (docs/ALGORITHMS.md section 7). */
  double min_part_confidence = 0.0;
  /** \brief An extremity on a cut end (an ending made by cutting a loop of
   * the skeleton where a limb touched the body, TreeVertex::cut) less
   * confident than this is not reported: it is missing and the frame partial
   * (0: off). Past a cut the hull is the body the limb touches, so a cut end
   * can be a hand, an elbow or a hip; a free ending needs no such margin.
   * The default is measured in docs/ALGORITHMS.md section 7 (needs
   * `confidence`). */
  double min_cut_end_confidence = 0.1;
  /** \brief The fan rule (ModelTree::BetweenRule::Fan): two neighbours
   * whose places across the palm (their branches' mean points along the
   * line of knuckles) are closer than this many of their mean hull radii
   * cannot be told apart: both are reported missing and the frame partial
   * (0: off). Measured in docs/ALGORITHMS.md section 5. */
  double fan_min_gap = 1.5;
  /** \brief The fan rule names the parts after the chain's first (the
   * fingers) by their order across the palm from the first, so only when
   * the fan is whole: when any part of the chain is missing (a stub, a
   * finger the tree lacks, an unclear neighbour, an ambiguous cut end, the
   * first itself), the others after the first are reported missing too,
   * and the frame is partial; the first (the thumb), found by its own rule,
   * stays. false: they keep their names. Measured in docs/ALGORITHMS.md
   * section 5. */
  bool fan_whole = true;
  AlignmentLimits limits;  ///< largest trees aligned (larger: aborted, tree_too_large)
};

/** \brief Whether extremities on capped cut ends are dropped: the
 * parameters' choice, or the model's when they leave it to the model. */
bool dropsRestingEnds(const MatchingParameters& params, const ModelTree& model);

/** \brief How the between constraints were settled (for messages and tests). */
struct BetweenReport {
  bool applied = false;  ///< the model has between constraints and they were used
  int orders_tried = 0;  ///< orders of the branches tried
  int orders_kept = 0;       ///< satisfy the chains (and the palm side)
  int palm_side_rejected = 0;  ///< orders refused for the palm side
  bool changed = false;      ///< the optimum's order was replaced
  bool satisfied = true;  ///< the reported labelling satisfies the chains
  /** \brief The fan rule: data branches too close to a neighbour across the
   * palm to be ordered (fan_min_gap). */
  std::vector<int> unclear;
};

/** \brief Matching stage: aligns a data tree with a model tree and labels the parts.
 *
 * Computes the optimal homeomorphic alignment of the data tree (from the
 * graph stage) with the model tree: the common kernel reached by deleting
 * and merging edges of both at the least cost, on weights normalised to
 * total 1, under the model's coordinate constraints, then settles the
 * order of symmetric branches with the between constraints and labels each
 * model part with its data vertex (the limb tip for an extremity). A frame
 * whose distance exceeds the threshold, or that cannot be matched, is a
 * FrameResult with a reason, not an exception (docs/ALGORITHMS.md sections
 * 4 and 5; the result: docs/FORMATS.md section 3; models: section 5).
 *
 * Parameters (MatchingParameters; setters for the common ones):
 * - setModel(): the model tree; required (io::readModel).
 * - setInputTree(): the data tree; required (world units, metres).
 * - setThreshold(): T_d on the normalised distance (default 2.0).
 * - setUpDirection(): world up for the coordinate constraints (default +z).
 * - setChirality(): which hand (default Chirality::None: the model's).
 * - setUseCoordinateConstraints() / setUseBetweenConstraints(): default true.
 * - setKeepBestWhenUnsatisfiable(): default false (abort).
 * - setParameters(): every other field: thickness_weight (default 0.5),
 *   min_limb_ratio (0.65), min_cut_end_confidence (0.1), limits, ...
 *
 * \code
 * #include <topopose/io/model_io.h>
 * #include <topopose/matching/tree_matching_registration.h>
 *
 * // tree: a topopose::SkeletonTree (SkeletonGraphEstimation::getTree())
 * topopose::matching::TreeMatchingRegistration reg;
 * reg.setModel(topopose::io::readModel("human", {"data/models"}));
 * reg.setInputTree(tree);
 * reg.setThreshold(2.0);
 * topopose::FrameResult result;
 * if (reg.align(result))
 *   for (const topopose::LabelledPart& p : result.parts) std::cout << p.name << '\n';
 * \endcode
 */
class TreeMatchingRegistration {
 public:
  using Ptr = std::shared_ptr<TreeMatchingRegistration>;  ///< shared pointer, as PCL classes have
  using ConstPtr = std::shared_ptr<const TreeMatchingRegistration>;  ///< shared pointer to const

  void setModel(const ModelTree& model) { model_ = model; }  ///< the model tree (required)
  const ModelTree& getModel() const { return model_; }  ///< see setModel()
  void setInputTree(const SkeletonTree& tree) { tree_ = tree; }  ///< the data tree to label (required)
  const SkeletonTree& getInputTree() const { return tree_; }  ///< see setInputTree()
  void setParameters(const MatchingParameters& p) { params_ = p; }  ///< every parameter at once
  const MatchingParameters& getParameters() const { return params_; }  ///< the parameters in use
  void setThreshold(double t) { params_.threshold = t; }  ///< MatchingParameters::threshold (default 2.0)
  double getThreshold() const { return params_.threshold; }  ///< see setThreshold()
  void setUpDirection(const Eigen::Vector3d& up) { params_.up = up; }  ///< MatchingParameters::up (default +z)
  const Eigen::Vector3d& getUpDirection() const { return params_.up; }  ///< see setUpDirection()
  void setChirality(Chirality c) { params_.chirality = c; }  ///< MatchingParameters::chirality (default None: the model's)
  Chirality getChirality() const { return params_.chirality; }  ///< see setChirality()
  void setUseCoordinateConstraints(bool on) { params_.coordinate_constraints = on; }  ///< MatchingParameters::coordinate_constraints (default true)
  bool getUseCoordinateConstraints() const { return params_.coordinate_constraints; }  ///< see setUseCoordinateConstraints()
  void setUseBetweenConstraints(bool on) { params_.between_constraints = on; }  ///< MatchingParameters::between_constraints (default true)
  bool getUseBetweenConstraints() const { return params_.between_constraints; }  ///< see setUseBetweenConstraints()
  void setKeepBestWhenUnsatisfiable(bool on) { params_.keep_best_when_unsatisfiable = on; }  ///< MatchingParameters::keep_best_when_unsatisfiable (default false)
  bool getKeepBestWhenUnsatisfiable() const { return params_.keep_best_when_unsatisfiable; }  ///< see setKeepBestWhenUnsatisfiable()

  /** \brief Fills `result` (status, reason, message, distance, threshold,
   * model, parts, tree); returns result.matched. Frames that cannot be
   * matched are results with a reason, not exceptions. */
  bool align(FrameResult& result);

  /** \brief Keeps in `result` (this registration's last align()) only the
   * extremities that `other`, the same frame aligned on another tree of it
   * (the skeleton with its bumps kept), puts within `tolerance` (world units)
   * of the same place: the others are moved to `missing`, and a matched
   * frame becomes partial, its message naming them and `why`. Nothing
   * changes unless both are matched or partial. */
  void keepAgreedExtremities(FrameResult& result, const FrameResult& other, double tolerance,
                             const std::string& why) const;

  /** \brief The final alignment of the last align() (model / data vertices). */
  const Alignment& getAlignment() const { return alignment_; }
  const BetweenReport& getBetweenReport() const { return between_; }  ///< how the last align() settled the between constraints
  const std::string& getClassName() const { return name_; }  ///< "TreeMatchingRegistration", for messages

  /** \brief Where the branch of data vertex `vertex` (a leaf) leaves the rest
   * of the tree: its junction (the first vertex of degree >= 3 on the way in)
   * and the unit direction and length of its first edge from there. */
  struct BranchStart {
    Eigen::Vector3d junction = Eigen::Vector3d::Zero();  ///< world position of the junction
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< unit direction of the first edge
    double length = 0.0;  ///< length of the first edge (world units)
  };
  static BranchStart branchStart(const SkeletonTree& tree, int vertex);  ///< see BranchStart

 private:
  /** \brief The DP with the constraint filter, optional pins and forbidden pairs. */
  HomeomorphicAlignment::Status run(const std::vector<int>& pins, bool constrained,
                                    Alignment& out, std::string& why,
                                    const std::vector<std::vector<int>>& forbidden = {}) const;
  void computeConfidence(FrameResult& result) const;
  /** \brief Names the parts of each symmetric group of `alt` as in the
   * current alignment wherever they hold the same data vertex (a swap within
   * a group is not a different labelling). */
  void keepSymmetricNames(Alignment& alt) const;
  /** \brief Moves the extremities below min_part_confidence, and those on
   * cut ends below min_cut_end_confidence, to `missing`. */
  void dropAmbiguousParts(FrameResult& result) const;
  /** \brief The coordinate constraints as a filter on (model path, data path)
   * pairs (needs constraint_need_). */
  HomeomorphicAlignment::PairFilter constraintFilter() const;
  /** \brief Removes the extremities on capped cut ends (see drop_resting_ends); their names. */
  std::vector<std::string> dropRestingEnds(FrameResult& result) const;
  /** \brief Removes the stub extremities (see min_limb_ratio) from the parts; their names. */
  std::vector<std::string> dropStubs(FrameResult& result) const;
  /** \brief Where the between-constrained branches of an alignment leave
   * the hand: base points, the hand's axis from the wrist and the palm side. */
  struct ChainGeometry {
    std::map<int, Eigen::Vector3d> base;  ///< data vertex -> base point (projected when n known)
    std::map<int, Eigen::Vector3d> tip;
    bool has_axis = false, has_normal = false;
    Eigen::Vector3d wrist = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::Zero(),
                    normal = Eigen::Vector3d::Zero();
  };
  /** \brief An order of the chain's branches that the between rules keep. */
  struct ChainOrder {
    std::vector<int> m2d;  ///< the alignment's model -> data with that order
    int side;              ///< palmSide()
    bool identity;         ///< the alignment's own order
  };
  /** \brief The geometry of the data vertices `data` of alignment `m2d`. */
  ChainGeometry chainGeometry(const std::vector<int>& m2d, const std::vector<int>& data) const;
  /** \brief The between-chain parts that `m2d` places. */
  std::vector<int> chainMembers(const std::vector<int>& m2d) const;
  /** \brief The orders of `members`' branches in `m2d` the between rules
   * keep (fan or ball rule, then the palm side); counts them in `report`. */
  std::vector<ChainOrder> keptOrders(const std::vector<int>& m2d, const std::vector<int>& members,
                                     BetweenReport& report) const;
  /** \brief Whether the between rules would keep `m2d`'s own order (always,
   * when the last align() did not apply them): an alternative labelling
   * that breaks them is not one the frame may report. */
  bool orderAdmissible(const std::vector<int>& m2d) const;
  /** \brief The cheapest alignment with `members` pinned as one of the
   * first 24 orders of `kept` places them, within `forbidden`
   * (an infinite distance when none aligns). */
  Alignment cheapestOrder(const std::vector<ChainOrder>& kept, const std::vector<int>& members,
                          const std::vector<std::vector<int>>& forbidden) const;
  /** \brief Replaces `alt` (an alternative labelling, `forbidden` its
   * banned pairs) by the cheapest alignment, within the same bans, that
   * puts its between-constrained branches in an order the rules keep;
   * false (and `alt` unchanged) when there is none. */
  bool settleAlternative(Alignment& alt, const std::vector<std::vector<int>>& forbidden) const;
  bool chainsHold(const ChainGeometry& geo, const std::vector<int>& model_to_data) const;
  /** \brief The fan rule (ModelTree::BetweenRule::Fan): the assignments of
   * the chain's matched `members` to their data branches `data` it keeps:
   * the chain's first part on the branch whose base is nearest the root
   * along the hand's axis and thickest (by rank), the others in every order
   * that holds the ball rule and starts at the end nearest the first; each
   * is alignment `from` with the members reassigned. */
  std::vector<std::vector<int>> fanOrders(const ChainGeometry& geo, const std::vector<int>& from,
                                          const std::vector<int>& members,
                                          const std::vector<int>& data,
                                          std::vector<int>& unclear) const;
  /** \brief Moves the chain's parts on BetweenReport::unclear branches to `missing`. */
  void dropUnclearOrder(FrameResult& result) const;
  /** \brief With fan_whole: the chain's parts after the first go to
   * `missing` when one of them is missing. */
  void dropIncompleteFan(FrameResult& result) const;
  /** \brief Whether alignment m2d names a data vertex of a between chain's
   * part by another part of that chain than the frame's own alignment does. */
  bool reordersChain(const std::vector<int>& m2d) const;
  /** \brief Moves the named parts to `missing`; the smallest confidence of
   * the extremities left (none when none has one). */
  std::optional<double> moveToMissing(FrameResult& result, const std::vector<std::string>& names) const;
  /** \brief A matched frame becomes partial because of `why`; a partial one
   * adds `why` to its message. */
  void demoteToPartial(FrameResult& result, const std::string& why) const;
  /** \brief Length-weighted mean hull radius of the branch from ending d to
   * its junction (0 when the tree has no radii). */
  double branchRadius(int d) const;
  /** \brief Mean of the branch's vertices from ending d (its tip counted)
   * up to its junction (not counted). */
  Eigen::Vector3d branchMean(int d) const;
  /** \brief +1 palm side agrees with the chirality, -1 disagrees, 0 unknown. */
  int palmSide(const ChainGeometry& geo, const std::vector<int>& model_to_data) const;
  void settleBetween(FrameResult& result);
  void settleSymmetric();
  void fillParts(FrameResult& result) const;
  /** \brief The labelled parts of an alignment of the current trees. */
  std::vector<LabelledPart> partsOf(const Alignment& alignment) const;
  Eigen::Vector3d tipOf(int data_vertex) const;

  ModelTree model_;
  SkeletonTree tree_;
  MatchingParameters params_;
  Alignment alignment_;
  BetweenReport between_;
  bool keep_all_ = true;  ///< the mode of the current alignment (false: partial)
  WeightedTree weighted_model_, weighted_data_;        ///< of the current align()
  HomeomorphicAlignment::PairFilter constraint_filter_;  ///< of the current align()
  /** \brief Per coordinate constraint of the model, the displacement it needs
   * (world units), for the current align(). */
  std::vector<double> constraint_need_;
  /** \brief Alignments tried again when the reported parts break a coordinate
   * constraint (see run()). */
  static constexpr int kConstraintRetries = 4;
  std::string name_ = "TreeMatchingRegistration";
};

}  // namespace topopose::matching
