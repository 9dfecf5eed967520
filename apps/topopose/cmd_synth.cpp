// topopose synth: write a synthetic capture (rig.yaml, silhouettes, truth).
#include "command.h"

#include "topopose/common/error.h"
#include "topopose/synth/bvh_pose.h"
#include "topopose/synth/capture.h"

#include <memory>

namespace topopose::app {

namespace {

TOPOPOSE_COMMAND("synth", "write a synthetic capture (rig.yaml, silhouettes, ground truth)",
                 ([](CLI::App& sub) {
  struct Opts {
    std::string model, bvh, joint_map, image_size = "640x480", out, pose = "random",
        side = "right", flexion, spread;
    double tilt = 0;
    int poses = 4, cameras = 8, max_frames = 0, frame_step = 1, depth_cameras = 0;
    unsigned seed = 1;
    bool overhead = false, quiet = false;
    double volume_scale = 1.0;
    synth::DepthSensorModel sensor;
  };
  auto o = std::make_shared<Opts>();
  sub.add_option("--model", o->model, "subject: human, hand or quadruped")->required();
  auto* poses = sub.add_option("--poses", o->poses, "number of frames (random poses), default 4");
  auto* bvh = sub.add_option("--bvh", o->bvh, "pose the subject by the frames of this BVH file");
  poses->excludes(bvh);
  bvh->excludes(poses);
  sub.add_option("--max-frames", o->max_frames,
                 "with --bvh: at most this many frames, counted after --frame-step (0 = all)");
  sub.add_option("--frame-step", o->frame_step,
                 "with --bvh: use every K-th frame of the file (frames 0, K, 2K, ...), default 1")
      ->needs(bvh);
  sub.add_option("--joint-map", o->joint_map,
                 "with --bvh: JSON file mapping roles (head, neck, pelvis, hand_l, hand_r, "
                 "foot_l, foot_r) to the file's joint names")
      ->needs(bvh);
  sub.add_option("--cameras", o->cameras, "number of cameras on the ring, default 8");
  sub.add_flag("--overhead", o->overhead, "add one camera above the subject, looking down");
  sub.add_option("--volume-scale", o->volume_scale,
                 "the volume this many times as large along each side, about its centre (a "
                 "hand's keeps its bottom face), the cameras placed for it: a room larger than "
                 "the subject (default 1, at most 8)");
  sub.add_option("--image-size", o->image_size, "image size WxH, default 640x480");
  sub.add_option("--seed", o->seed, "random seed; frame k uses seed + k; default 1");
  sub.add_option("--pose", o->pose,
                 "pose preset: random (default), rest (A-pose / open hand / standing); human "
                 "only: hand_on_hip (left hand on the hip, a tunnel in the hull), arms_raised "
                 "(both arms up above the head, legs apart: an X), arms_crossed (forearms "
                 "crossed in front of the chest), hands_on_hips (two tunnels), "
                 "arms_along_body (arms hanging straight down against the torso); the human "
                 "presets but rest turn the subject about the up axis by the seed, and the new "
                 "ones vary their angles by a few degrees");
  sub.add_option("--side", o->side, "hand: right (default) or left");
  sub.add_option("--flexion", o->flexion,
                 "hand, random poses: MIN:MAX, each finger's flexion drawn in this range, as a "
                 "fraction of a fist (default 0.05:0.45)");
  sub.add_option("--spread", o->spread,
                 "hand, random poses: MIN:MAX, the fingers' spread drawn in this range, as a "
                 "fraction of the open hand's (default 1:1; 0: closed together, touching)");
  sub.add_option("--tilt", o->tilt,
                 "hand, random poses: tilt the hand and forearm about a random horizontal axis "
                 "through the wrist by up to this many degrees (default 0, at most 90)");
  sub.add_option("--depth-cameras", o->depth_cameras,
                 "depth images from this many cameras instead of silhouettes (default 0)")
      ->check(CLI::Range(0, 99));
  sub.add_option("--depth-noise", o->sensor.noise,
                 "depth cameras: noise, metres of standard deviation at 1 m, growing with the "
                 "square of the depth (default 0)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--depth-step", o->sensor.step,
                 "depth cameras: quantisation step at 1 m, metres, growing likewise (default 0)")
      ->check(CLI::NonNegativeNumber);
  sub.add_flag("--drop-edges", o->sensor.drop_edges,
               "depth cameras: no return on pixels next to a depth edge or the background");
  sub.add_option("--holes", o->sensor.holes,
                 "depth cameras: this fraction of the measured pixels lost in holes of radius "
                 "1-3 pixels (default 0)")
      ->check(CLI::Range(0.0, 0.9));
  sub.add_flag("--quiet", o->quiet, "no progress lines on stderr");
  sub.add_option("--out", o->out, "output folder (created)")->required();
  return std::function<int()>{[o]() {
    synth::CaptureOptions c;
    const auto kind = synth::subjectKindFromString(o->model);
    if (!kind)
      throw InputError("--model \"" + o->model + "\": expected human, hand or quadruped");
    c.kind = *kind;
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(o->image_size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 ||
        (x != 'x' && x != 'X'))
      throw InputError("--image-size \"" + o->image_size + "\": expected WxH, e.g. 640x480");
    c.width = w;
    c.height = h;
    c.poses = o->poses;
    c.bvh = o->bvh;
    c.max_frames = o->max_frames;
    c.frame_step = o->frame_step;
    c.joint_map = o->joint_map;
    c.cameras = o->cameras;
    c.seed = o->seed;
    c.overhead = o->overhead;
    c.volume_scale = o->volume_scale;
    c.pose_preset = o->pose;
    c.side = o->side;
    // "MIN:MAX" of --flexion and --spread.
    auto range = [](const std::string& text, const char* flag, double& lo, double& hi) {
      if (text.empty()) return;
      char colon = 0, extra = 0;
      if (std::sscanf(text.c_str(), "%lf%c%lf%c", &lo, &colon, &hi, &extra) != 3 || colon != ':')
        throw InputError(std::string(flag) + " \"" + text + "\": expected MIN:MAX, e.g. 0.3:1");
    };
    range(o->flexion, "--flexion", c.flexion_min, c.flexion_max);
    range(o->spread, "--spread", c.spread_min, c.spread_max);
    c.tilt_max = o->tilt;
    c.depth_cameras = o->depth_cameras;
    c.sensor = o->sensor;
    c.progress = !o->quiet;
    synth::writeCapture(c, o->out);
    return 0;
  }};
}));

}  // namespace
}  // namespace topopose::app
