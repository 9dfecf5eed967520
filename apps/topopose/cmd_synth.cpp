// topopose synth: write a synthetic capture (rig.yaml, silhouettes, truth).
#include "command.h"

#include "topopose/common/error.h"
#include "topopose/synth/capture.h"

#include <memory>

namespace topopose::app {

namespace {

TOPOPOSE_COMMAND("synth", "write a synthetic capture (rig.yaml, silhouettes, ground truth)",
                 ([](CLI::App& sub) {
  struct Opts {
    std::string model, bvh, image_size = "640x480", out, pose = "random", side = "right";
    int poses = 4, cameras = 8, max_frames = 0;
    unsigned seed = 1;
    bool overhead = false, quiet = false;
  };
  auto o = std::make_shared<Opts>();
  sub.description(
      "Writes a synthetic multi-view capture of a subject made of capsules and ellipsoids,\n"
      "with its ground truth, so that the whole pipeline can be run and scored:\n"
      "  OUT/rig.yaml               cameras cam00.. on a ring around the acquisition volume,\n"
      "                             all looking at its centre (FORMATS.md section 1)\n"
      "  OUT/camNN/%06d.png         exact silhouettes (255 = subject), frames 0..K-1\n"
      "  OUT/truth/<frame>.json     true part positions (FORMATS.md section 4)\n"
      "Models: human (1.75 m, +z up, volume [-1.2,-1.2,0]..[1.2,1.2,2.2]), hand (fingers\n"
      "towards +z, the forearm leaves the volume through its bottom face), quadruped.\n"
      "Poses: seeded random plausible poses (default), or the frames of a BVH file\n"
      "(--bvh; human or hand; units and Y-up axes of the file are converted).\n\n"
      "Examples:\n"
      "  topopose synth --model human --poses 10 --out capture\n"
      "  topopose synth --model hand --side left --cameras 6 --image-size 800x600 --out hand\n"
      "  topopose synth --model human --bvh walk.bvh --max-frames 50 --out walk\n"
      "then: topopose run --rig capture/rig.yaml --model human --out res &&\n"
      "      topopose eval --results res --truth capture/truth");
  sub.add_option("--model", o->model, "subject: human, hand or quadruped")->required();
  auto* poses = sub.add_option("--poses", o->poses, "number of frames (random poses), default 4");
  auto* bvh = sub.add_option("--bvh", o->bvh, "pose the subject by the frames of this BVH file");
  poses->excludes(bvh);
  bvh->excludes(poses);
  sub.add_option("--max-frames", o->max_frames, "with --bvh: at most this many frames (0 = all)");
  sub.add_option("--cameras", o->cameras, "number of cameras on the ring, default 8");
  sub.add_flag("--overhead", o->overhead, "add one camera above the subject, looking down");
  sub.add_option("--image-size", o->image_size, "image size WxH, default 640x480");
  sub.add_option("--seed", o->seed, "random seed; frame k uses seed + k; default 1");
  sub.add_option("--pose", o->pose,
                 "pose preset: random (default), rest (A-pose / open hand / standing), "
                 "hand_on_hip (human: left hand on the hip, a tunnel in the hull)");
  sub.add_option("--side", o->side, "hand: right (default) or left");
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
    c.cameras = o->cameras;
    c.seed = o->seed;
    c.overhead = o->overhead;
    c.pose_preset = o->pose;
    c.side = o->side;
    c.progress = !o->quiet;
    synth::writeCapture(c, o->out);
    return 0;
  }};
}));

}  // namespace
}  // namespace topopose::app
