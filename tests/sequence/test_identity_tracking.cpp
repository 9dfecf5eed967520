// The sequence pass keeps left and right through a take: known answers on
// hand-made walks whose frames label the sides at random.
#include "topopose/sequence/identity_tracking.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <random>

using topopose::FrameResult;
using topopose::LabelledPart;
using topopose::ModelTree;
namespace sequence = topopose::sequence;

namespace {

ModelTree human() {
  ModelTree m;
  m.name = "human";
  m.parts = {"head", "neck", "pelvis", "hand_l", "hand_r", "foot_l", "foot_r"};
  m.symmetric = {{3, 4}, {5, 6}};
  // head-neck-pelvis, the hands on the neck, the feet on the pelvis.
  for (const auto& [a, b] : std::vector<std::pair<int, int>>{{0, 1}, {1, 2}, {1, 3}, {1, 4}, {2, 5}, {2, 6}})
    m.edges.push_back({a, b, 1.0});
  return m;
}

// The true position of each part at frame f: a walk along x, the hands
// 0.4 m apart swinging, the feet 0.2 m apart stepping.
Eigen::Vector3d truth(const std::string& name, int f) {
  const double x = 0.05 * f, s = 0.15 * std::sin(0.5 * f);
  if (name == "head") return {x, 0, 1.7};
  if (name == "neck") return {x, 0, 1.45};
  if (name == "pelvis") return {x, 0, 0.95};
  if (name == "hand_l") return {x + s, 0.2, 0.9};
  if (name == "hand_r") return {x - s, -0.2, 0.9};
  if (name == "foot_l") return {x - s, 0.1, 0.05};
  return {x + s, -0.1, 0.05};  // foot_r
}

// Frame f labelled with the sides of each pair swapped when the bit says so.
FrameResult frame(int f, bool swap_hands, bool swap_feet) {
  FrameResult r;
  r.frame = f;
  r.matched = true;
  r.model = "human";
  for (const std::string& name : human().parts) {
    LabelledPart p;
    p.name = name;
    std::string truth_name = name;
    if (swap_hands && name.rfind("hand", 0) == 0) truth_name = name == "hand_l" ? "hand_r" : "hand_l";
    if (swap_feet && name.rfind("foot", 0) == 0) truth_name = name == "foot_l" ? "foot_r" : "foot_l";
    p.position = truth(truth_name, f);
    r.parts.push_back(p);
  }
  return r;
}

const LabelledPart& part(const FrameResult& r, const std::string& name) {
  for (const auto& p : r.parts)
    if (p.name == name) return p;
  throw std::runtime_error("no part " + name);
}

// Whether the frame's labels are the truth's sides (true) or the mirror.
bool straight(const FrameResult& r, const std::string& a) {
  return (part(r, a).position - truth(a, r.frame)).norm() < 1e-9;
}

}  // namespace

TEST(IdentityTracking, RandomSidesComeOutConsistent) {
  std::mt19937 rng(11);
  std::bernoulli_distribution coin(0.5);
  std::vector<FrameResult> take;
  for (int f = 0; f < 60; ++f) take.push_back(frame(f, coin(rng), coin(rng)));
  // Shuffled: the pass orders the frames itself.
  std::shuffle(take.begin(), take.end(), rng);
  const auto report = sequence::trackIdentities(take, human());
  ASSERT_EQ(report.frames.size(), 60u);
  EXPECT_EQ(report.segments, 1);
  for (std::size_t i = 0; i < take.size(); ++i) EXPECT_EQ(take[i].frame, static_cast<int>(i));
  // Every frame has the first frame's sides, pair by pair.
  const bool hands = straight(take[0], "hand_l"), feet = straight(take[0], "foot_l");
  int changed = 0;
  for (const FrameResult& r : take) {
    EXPECT_EQ(straight(r, "hand_l"), hands) << "frame " << r.frame;
    EXPECT_EQ(straight(r, "hand_r"), hands) << "frame " << r.frame;
    EXPECT_EQ(straight(r, "foot_l"), feet) << "frame " << r.frame;
    EXPECT_EQ(part(r, "head").position, truth("head", r.frame));
    changed += report.frames[static_cast<std::size_t>(r.frame)].changed;
  }
  EXPECT_EQ(changed, report.changed);
  EXPECT_GT(report.changed, 10);
  EXPECT_EQ(report.frames[0].why, "segment start");
  EXPECT_FALSE(report.frames[0].changed);
  // Run again: nothing moves, and each frame's `track` still says what the
  // pass made of the matching's output.
  const std::vector<FrameResult> once = take;
  const auto again = sequence::trackIdentities(take, human());
  EXPECT_EQ(again.changed, report.changed);
  for (std::size_t i = 0; i < take.size(); ++i) {
    EXPECT_EQ(*take[i].track, *once[i].track) << "frame " << take[i].frame;
    for (std::size_t k = 0; k < take[i].parts.size(); ++k)
      EXPECT_EQ(take[i].parts[k].name, once[i].parts[k].name);
  }
}

// A partial frame that lost one hand: the other keeps its side; the missing
// list follows the swap.
TEST(IdentityTracking, APartialFrameFollowsItsNeighbours) {
  std::vector<FrameResult> take = {frame(0, false, false), frame(1, true, false), frame(2, false, false)};
  FrameResult& p = take[1];
  p.matched = false;
  p.partial = true;
  // Frame 1 labels the true left hand "hand_r" (swapped) and lost the other.
  p.parts.erase(std::remove_if(p.parts.begin(), p.parts.end(),
                               [](const LabelledPart& x) { return x.name == "hand_l"; }),
                p.parts.end());
  p.missing = {"hand_l"};
  const auto report = sequence::trackIdentities(take, human());
  EXPECT_TRUE(report.frames[1].changed);
  ASSERT_EQ(report.frames[1].swapped, std::vector<std::string>({"hand_l/hand_r"}));
  EXPECT_EQ(take[1].missing, std::vector<std::string>({"hand_r"}));
  EXPECT_EQ(part(take[1], "hand_l").position, truth("hand_l", 1));
  EXPECT_FALSE(report.frames[0].changed);
  EXPECT_FALSE(report.frames[2].changed);
}

// Aborted frames are bridged up to max_gap frame numbers; a longer gap
// starts a new segment, whose first frame keeps its own labelling.
TEST(IdentityTracking, GapsAreBridgedOrStartASegment) {
  std::vector<FrameResult> take = {frame(0, false, false), frame(1, false, false)};
  FrameResult aborted;
  aborted.frame = 2;
  aborted.abort(topopose::AbortReason::EmptyHull, "empty");
  take.push_back(aborted);
  take.push_back(frame(4, true, true));    // gap of 3: bridged, swapped back
  take.push_back(frame(20, true, true));   // gap of 16: a new segment
  take.push_back(frame(21, false, false)); // follows frame 20's sides
  const auto report = sequence::trackIdentities(take, human());
  EXPECT_EQ(report.segments, 2);
  EXPECT_EQ(report.frames[2].why, "no parts");
  EXPECT_TRUE(report.frames[3].changed);
  EXPECT_TRUE(straight(take[3], "hand_l"));
  EXPECT_EQ(report.frames[4].why, "segment start");
  EXPECT_FALSE(report.frames[4].changed);
  EXPECT_TRUE(report.frames[5].changed);
  EXPECT_FALSE(straight(take[5], "hand_l"));
  EXPECT_FALSE(straight(take[5], "foot_l"));
  sequence::TrackOptions wide;
  wide.max_gap = 20;
  std::vector<FrameResult> again = take;
  EXPECT_EQ(sequence::trackIdentities(again, human(), wide).segments, 1);
}

// With the subject's front known, every segment is named so that hand_l
// and foot_l are on the subject's left (up x front) where the segment
// starts: the walk goes along +x, so its left is +y.
TEST(IdentityTracking, AKnownFrontNamesTheSubjectsLeftInEverySegment) {
  std::mt19937 rng(5);
  std::bernoulli_distribution coin(0.5);
  auto take = [&] {
    std::vector<FrameResult> t;
    for (int f = 0; f < 30; ++f) t.push_back(frame(f, f == 0 || coin(rng), f == 0 || coin(rng)));
    for (int f = 50; f < 60; ++f) t.push_back(frame(f, f == 50 || coin(rng), f == 50 || coin(rng)));
    return t;
  };
  sequence::TrackOptions options;
  options.front = Eigen::Vector3d(1, 0, 0);
  std::vector<FrameResult> a = take();
  const auto report = sequence::trackIdentities(a, human(), options);
  EXPECT_EQ(report.segments, 2);
  for (const FrameResult& r : a) {
    EXPECT_TRUE(straight(r, "hand_l")) << "frame " << r.frame;
    EXPECT_TRUE(straight(r, "foot_r")) << "frame " << r.frame;
  }
  EXPECT_EQ(report.frames[0].why, "front");
  EXPECT_TRUE(report.frames[0].changed);  // frame 0 had both pairs the wrong way
  EXPECT_EQ(report.frames[30].why, "front");
  EXPECT_EQ(report.frames[1].why, "motion");

  // Facing the other way: the mirror, on every frame.
  options.front = Eigen::Vector3d(-1, 0.2, 0.3);  // only its part across up counts
  std::vector<FrameResult> b = take();
  sequence::trackIdentities(b, human(), options);
  for (const FrameResult& r : b) {
    EXPECT_FALSE(straight(r, "hand_l")) << "frame " << r.frame;
    EXPECT_FALSE(straight(r, "foot_l")) << "frame " << r.frame;
  }
  // Without a front, frame 0's labelling (both pairs swapped) is kept.
  std::vector<FrameResult> c = take();
  sequence::trackIdentities(c, human());
  for (int i : {0, 10, 29}) EXPECT_FALSE(straight(c[static_cast<std::size_t>(i)], "hand_l"));
}

// Feet whose tips point along `forward` from their skeleton ends (toes),
// but for the frames in `backward`.
std::vector<FrameResult> withToes(std::vector<FrameResult> take, const Eigen::Vector3d& forward,
                                  const std::vector<int>& backward = {}) {
  for (FrameResult& r : take)
    for (LabelledPart& p : r.parts) {
      const bool back = std::count(backward.begin(), backward.end(), r.frame) > 0;
      p.skeleton_position = p.position;
      if (p.name.rfind("foot", 0) == 0) p.skeleton_position -= (back ? -0.12 : 0.12) * forward;
    }
  return take;
}

TEST(IdentityTracking, TheFeetTellTheSubjectsLeftWithoutAFront) {
  ModelTree model = human();
  model.facing = {5, 6};
  std::mt19937 rng(11);
  std::bernoulli_distribution coin(0.5);
  std::vector<FrameResult> take;
  for (int f = 0; f < 40; ++f) take.push_back(frame(f, f == 0 || coin(rng), f == 0 || coin(rng)));
  // Toes along +x: the subject's left is +y, where the truth has hand_l and
  // foot_l; the cue is wrong on three frames (a foot pointing back).
  std::vector<FrameResult> a = withToes(take, Eigen::Vector3d(1, 0, 0), {7, 20, 21});
  const auto report = sequence::trackIdentities(a, model);
  for (const FrameResult& r : a) {
    EXPECT_TRUE(straight(r, "hand_l")) << "frame " << r.frame;
    EXPECT_TRUE(straight(r, "foot_l")) << "frame " << r.frame;
  }
  EXPECT_EQ(report.frames[0].why, "facing");
  EXPECT_TRUE(report.frames[0].changed);  // frame 0 had both pairs the wrong way
  // Toes along -x: the mirror.
  std::vector<FrameResult> b = withToes(take, Eigen::Vector3d(-1, 0, 0));
  sequence::trackIdentities(b, model);
  for (const FrameResult& r : b) EXPECT_FALSE(straight(r, "hand_l")) << "frame " << r.frame;
  // Weight 0: the cue is off, frame 0 keeps its (swapped) labelling.
  std::vector<FrameResult> c = withToes(take, Eigen::Vector3d(1, 0, 0));
  sequence::TrackOptions off;
  off.facing_weight = 0;
  const auto rc = sequence::trackIdentities(c, model, off);
  EXPECT_EQ(rc.frames[0].why, "segment start");
  for (int i : {0, 10, 39}) EXPECT_FALSE(straight(c[static_cast<std::size_t>(i)], "hand_l"));
}

TEST(IdentityTracking, AGivenFrontOutweighsTheFeetAtTheStart) {
  ModelTree model = human();
  model.facing = {5, 6};
  std::vector<FrameResult> take;
  for (int f = 0; f < 3; ++f) take.push_back(frame(f, false, false));
  // Three frames whose feet point back: the front (+x, left +y) still names
  // the sides at the start, and motion keeps them.
  std::vector<FrameResult> a = withToes(take, Eigen::Vector3d(-1, 0, 0));
  sequence::TrackOptions options;
  options.front = Eigen::Vector3d(1, 0, 0);
  const auto report = sequence::trackIdentities(a, model, options);
  EXPECT_EQ(report.frames[0].why, "front");
  EXPECT_TRUE(straight(a[0], "hand_l"));
  EXPECT_TRUE(straight(a[0], "foot_l"));
}

// Two hands that pass each other along x: from the last place alone, the
// crossing looks like two hands that stop and turn back; carried on by their
// velocity, they keep their names.
TEST(IdentityTracking, PartsThatCrossKeepTheirNamesWithTheirVelocity) {
  auto take = [] {
    std::vector<FrameResult> t;
    for (int f = 0; f < 12; ++f) {
      FrameResult r;
      r.frame = f;
      r.matched = true;
      LabelledPart l, rr;
      l.name = "hand_l";
      rr.name = "hand_r";
      l.position = {-0.55 + 0.1 * f, 0.0, 1.0};  // meets hand_r between frames 5 and 6
      rr.position = {0.55 - 0.1 * f, 0.0, 1.0};
      r.parts = {l, rr};
      t.push_back(r);
    }
    return t;
  };
  auto keptNames = [](const std::vector<FrameResult>& t) {
    for (const FrameResult& r : t)
      if (std::abs(part(r, "hand_l").position.x() - (-0.55 + 0.1 * r.frame)) > 1e-9) return false;
    return true;
  };
  sequence::TrackOptions options;
  options.velocity = 1.0;
  std::vector<FrameResult> a = take();
  sequence::trackIdentities(a, human(), options);
  EXPECT_TRUE(keptNames(a));
  options.velocity = 0.0;
  std::vector<FrameResult> b = take();
  sequence::trackIdentities(b, human(), options);
  EXPECT_FALSE(keptNames(b));  // from frame 6 on, hand_l is the other hand
}

// A frame's labellings are renamed with its parts: the first stays its own.
TEST(IdentityTracking, LabellingsAreRenamedWithTheParts) {
  std::vector<FrameResult> take;
  for (int f = 0; f < 6; ++f) {
    take.push_back(frame(f, f % 2 == 1, false));
    take.back().labellings = {{0.2, take.back().parts}};
  }
  const auto report = sequence::trackIdentities(take, human());
  EXPECT_GT(report.changed, 0);
  for (const FrameResult& r : take) {
    ASSERT_EQ(r.labellings.size(), 1u);
    for (std::size_t i = 0; i < r.parts.size(); ++i) {
      EXPECT_EQ(r.labellings[0].parts[i].name, r.parts[i].name) << "frame " << r.frame;
      EXPECT_TRUE(r.labellings[0].parts[i].position.isApprox(r.parts[i].position));
    }
  }
}

TEST(IdentityTracking, LeftOfAPairIsTheOneNamedL) {
  EXPECT_EQ(sequence::leftOf("hand_l", "hand_r"), "hand_l");
  EXPECT_EQ(sequence::leftOf("foot_r", "foot_l"), "foot_l");
  EXPECT_EQ(sequence::leftOf("foot_fr", "foot_fl"), "foot_fl");
  EXPECT_EQ(sequence::leftOf("a", "b"), "a");
}

// Frames that label one hand of the pair: the hand keeps its name from where
// it was last seen. (Compared with the previous frame alone, naming it after
// the hand that frame missed cost nothing, so its name flipped each frame.)
TEST(IdentityTracking, ALoneHandKeepsItsNameThroughPartialFrames) {
  std::vector<FrameResult> take;
  for (int f = 0; f < 10; ++f) {
    FrameResult r = frame(f, false, false);
    if (f >= 2 && f <= 7) {
      r.matched = false;
      r.partial = true;
      r.parts.erase(std::remove_if(r.parts.begin(), r.parts.end(),
                                   [](const LabelledPart& x) { return x.name == "hand_r"; }),
                    r.parts.end());
      r.missing = {"hand_r"};
    }
    take.push_back(r);
  }
  const auto report = sequence::trackIdentities(take, human());
  EXPECT_EQ(report.changed, 0);
  for (const FrameResult& r : take) EXPECT_TRUE(straight(r, "hand_l")) << "frame " << r.frame;
}

namespace {

// Frame f of the walk with `name` put `off` away from where it is.
FrameResult displaced(int f, const std::string& name, const Eigen::Vector3d& off) {
  FrameResult r = frame(f, false, false);
  for (LabelledPart& p : r.parts)
    if (p.name == name) p.position += off;
  return r;
}

}  // namespace

// A frame whose own labelling puts a hand 0.5 m off, while its second best
// (a hair dearer) has it where the take says: the pass reports the second,
// and says so; with alignment_weight 0, or when the second costs far more,
// the frame keeps its own.
TEST(IdentityTracking, TheMotionChoosesAmongAFramesLabellings) {
  auto take = [](double second_distance) {
    std::vector<FrameResult> t;
    for (int f = 0; f < 12; ++f) {
      t.push_back(f == 6 ? displaced(f, "hand_r", {0, 0, 0.5}) : frame(f, false, false));
      t.back().labellings = {{0.30, t.back().parts}};
      t.back().distance = 0.30;
    }
    t[6].labellings.push_back({second_distance, frame(6, false, false).parts});
    return t;
  };
  std::vector<FrameResult> a = take(0.31);
  const auto report = sequence::trackIdentities(a, human());
  EXPECT_EQ(report.relabelled, 1);
  EXPECT_EQ(report.changed, 1);
  ASSERT_TRUE(a[6].track);
  EXPECT_EQ(a[6].track->labelling, 1);
  EXPECT_TRUE(a[6].track->changed);
  EXPECT_TRUE(straight(a[6], "hand_r"));
  EXPECT_DOUBLE_EQ(*a[6].distance, 0.31);
  const std::string note = "; the sequence pass reports labelling 1 (distance 0.31)";
  auto count = [](const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(a[6].message, note), 1) << a[6].message;
  EXPECT_EQ(a[5].message.find("sequence pass"), std::string::npos) << a[5].message;
  for (const FrameResult& r : a) {
    ASSERT_TRUE(r.track);
    if (r.frame != 6) {
      EXPECT_EQ(r.track->labelling, 0);
    }
  }
  // Run again: the same (the frame knows which labelling it reports).
  const auto again = sequence::trackIdentities(a, human());
  EXPECT_EQ(again.relabelled, 1);
  EXPECT_EQ(again.changed, 1);
  EXPECT_EQ(a[6].track->labelling, 1);
  EXPECT_TRUE(straight(a[6], "hand_r"));
  EXPECT_EQ(count(a[6].message, note), 1) << a[6].message;
  // The same frames moved 2 m apart from one another are not a take: frame 6
  // goes back to its own labelling, parts and distance with it.
  for (FrameResult& r : a) {
    const Eigen::Vector3d shift(2.0 * r.frame, 0, 0);
    for (LabelledPart& p : r.parts) p.position += shift;
    for (auto& l : r.labellings)
      for (LabelledPart& p : l.parts) p.position += shift;
  }
  EXPECT_EQ(sequence::trackIdentities(a, human()).relabelled, 0);
  EXPECT_EQ(a[6].track->labelling, 0);
  EXPECT_EQ(a[6].track->why, "independent");
  EXPECT_DOUBLE_EQ(*a[6].distance, 0.30);
  EXPECT_NEAR(part(a[6], "hand_r").position.z(), 1.4, 1e-9);  // its own: 0.5 m up
  EXPECT_EQ(a[6].message.find("sequence pass"), std::string::npos) << a[6].message;

  sequence::TrackOptions own;
  own.alignment_weight = 0;
  std::vector<FrameResult> b = take(0.31);
  EXPECT_EQ(sequence::trackIdentities(b, human(), own).relabelled, 0);
  EXPECT_FALSE(straight(b[6], "hand_r"));
  // 0.5 m off its path, a third of the body, against 0.6 dearer (x 4).
  std::vector<FrameResult> c = take(0.90);
  EXPECT_EQ(sequence::trackIdentities(c, human()).relabelled, 0);
  EXPECT_FALSE(straight(c[6], "hand_r"));
}

// An ambiguous frame (two labellings at one cost) between two clear ones
// is labelled with the one on their path; its own stub stays missing.
TEST(IdentityTracking, AnAmbiguousFrameBetweenClearOnesIsLifted) {
  auto take = [](bool with_stub) {
    std::vector<FrameResult> t;
    for (int f = 0; f < 10; ++f) t.push_back(frame(f, false, false));
    FrameResult& r = t[5];
    const auto wrong = displaced(5, "foot_l", {0.6, 0, 0}).parts;
    r.labellings = {{0.4, wrong}, {0.4, frame(5, false, false).parts}};
    r.abort(topopose::AbortReason::Ambiguous, "ambiguous: another labelling costs nearly the same");
    if (with_stub) r.missing = {"hand_l"};
    return t;
  };
  std::vector<FrameResult> a = take(false);
  const auto report = sequence::trackIdentities(a, human());
  EXPECT_EQ(report.lifted, 1);
  EXPECT_TRUE(a[5].matched);
  EXPECT_EQ(a[5].reason, topopose::AbortReason::None);
  ASSERT_TRUE(a[5].track);
  EXPECT_TRUE(a[5].track->lifted);
  EXPECT_EQ(a[5].track->labelling, 1);
  EXPECT_EQ(a[5].track->why, "lifted");
  EXPECT_TRUE(straight(a[5], "foot_l"));
  EXPECT_NE(a[5].message.find("sequence pass"), std::string::npos) << a[5].message;
  // Run again: still the lifted frame, labelled the same.
  EXPECT_EQ(sequence::trackIdentities(a, human()).lifted, 1);
  EXPECT_TRUE(a[5].matched);
  EXPECT_TRUE(a[5].track->lifted);
  EXPECT_EQ(a[5].track->why, "lifted");
  EXPECT_TRUE(straight(a[5], "foot_l"));
  // And once more without lifting: ambiguous again, as the matching left it.
  sequence::TrackOptions no_lift;
  no_lift.lift_margin = 0;
  EXPECT_EQ(sequence::trackIdentities(a, human(), no_lift).lifted, 0);
  EXPECT_TRUE(a[5].parts.empty());
  EXPECT_EQ(a[5].reason, topopose::AbortReason::Ambiguous);
  EXPECT_EQ(a[5].track->why, "ambiguous");

  std::vector<FrameResult> b = take(true);
  sequence::trackIdentities(b, human());
  EXPECT_TRUE(b[5].partial);
  EXPECT_EQ(b[5].missing, std::vector<std::string>{"hand_l"});
  EXPECT_TRUE(std::none_of(b[5].parts.begin(), b[5].parts.end(),
                           [](const LabelledPart& p) { return p.name == "hand_l"; }));

  // Not lifted: with the margin off, at the end of the take, or when both
  // labellings are off the path.
  sequence::TrackOptions never;
  never.lift_margin = 0;
  std::vector<FrameResult> c = take(false);
  EXPECT_EQ(sequence::trackIdentities(c, human(), never).lifted, 0);
  EXPECT_TRUE(c[5].parts.empty());
  EXPECT_EQ(c[5].track->why, "ambiguous");
  std::vector<FrameResult> d = take(false);
  d.resize(6);
  EXPECT_EQ(sequence::trackIdentities(d, human()).lifted, 0);
  std::vector<FrameResult> e = take(false);
  e[5].labellings[1].parts = displaced(5, "foot_l", {-0.6, 0, 0}).parts;
  EXPECT_EQ(sequence::trackIdentities(e, human()).lifted, 0);
}

// A hand 0.6 m off the path between its neighbours is flagged, not moved.
TEST(IdentityTracking, AJumpIsFlagged) {
  std::vector<FrameResult> take;
  for (int f = 0; f < 8; ++f)
    take.push_back(f == 4 ? displaced(f, "hand_l", {0, 0, 0.6}) : frame(f, false, false));
  const auto report = sequence::trackIdentities(take, human());
  EXPECT_EQ(report.jumps, 1);
  ASSERT_TRUE(take[4].track);
  EXPECT_EQ(take[4].track->jumps, std::vector<std::string>{"hand_l"});
  EXPECT_FALSE(take[4].track->changed);
  EXPECT_NEAR(part(take[4], "hand_l").position.z(), 1.5, 1e-9);
  for (const FrameResult& r : take)
    if (r.frame != 4) {
      EXPECT_TRUE(r.track->jumps.empty()) << "frame " << r.frame;
    }
}

// Frames that do not move like a take (here the walk sampled 37 frames
// apart: 1.85 m between frames, over a body size per frame): the motion
// says nothing, so no frame takes another labelling, none is lifted and
// none is flagged; without a cue or a front each keeps its sides.
TEST(IdentityTracking, IndependentPosesKeepTheirOwnLabellings) {
  std::vector<FrameResult> take;
  for (int f = 0; f < 10; ++f) {
    FrameResult r = frame(37 * f, f % 3 == 0, f % 2 == 0);
    r.frame = f;
    r.labellings = {{0.30, r.parts}};
    FrameResult moved = r;
    for (LabelledPart& p : moved.parts)
      if (p.name == "hand_r") p.position += Eigen::Vector3d(0, 0, 0.5);
    r.labellings.push_back({0.30, moved.parts});
    take.push_back(r);
  }
  take[4].labellings = {take[4].labellings[1], take[4].labellings[0]};
  take[4].abort(topopose::AbortReason::Ambiguous, "ambiguous");
  const std::vector<FrameResult> before = take;
  const auto report = sequence::trackIdentities(take, human());
  EXPECT_EQ(report.changed, 0);
  EXPECT_EQ(report.relabelled, 0);
  EXPECT_EQ(report.lifted, 0);
  EXPECT_EQ(report.jumps, 0);
  for (std::size_t i = 0; i < take.size(); ++i) {
    ASSERT_TRUE(take[i].track);
    EXPECT_EQ(take[i].track->why, i == 4 ? "ambiguous" : "independent") << i;
    ASSERT_EQ(take[i].parts.size(), before[i].parts.size());
    for (std::size_t k = 0; k < take[i].parts.size(); ++k)
      EXPECT_TRUE(take[i].parts[k].position.isApprox(before[i].parts[k].position)) << i;
  }
}
