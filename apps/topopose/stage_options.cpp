#include "stage_options.h"

#include "topopose/common/voxel_grid.h"
#include "topopose/pipeline/grid_fit.h"

#include <CLI/CLI.hpp>

#include <exception>
#include <sstream>
#include <string>

namespace topopose::app {

void addGridOption(CLI::App& app, int& grid) {
  std::ostringstream radius, thin, thick;
  radius << pipeline::kLimbRadiusVoxels;
  thin << pipeline::kThinLimbs;
  thick << pipeline::kThickLimbs;
  const std::string range = std::to_string(VoxelGrid::kMinGridSize) + ".." +
                            std::to_string(VoxelGrid::kMaxGridSize);
  CLI::Validator auto_or_n(
      [range](std::string& v) -> std::string {
        if (v == "auto") return {};
        std::size_t used = 0;
        int n = 0;
        try {
          n = std::stoi(v, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != v.size() || n < VoxelGrid::kMinGridSize || n > VoxelGrid::kMaxGridSize)
          return "expected auto or a whole number in " + range + ", got \"" + v + "\"";
        return {};
      },
      "auto|N");
  app.add_option_function<std::string>(
         "--grid",
         [&grid](const std::string& v) { grid = v == "auto" ? kAutoGrid : std::stoi(v); },
         "voxels along the longest side of the volume (" + range +
             "), or auto: each frame at " + std::to_string(kDefaultGrid) +
             " first, and again at a grid fitted to the subject when its end limbs (fingers, "
             "arms and legs, a tail) are thinner than " + thin.str() + " or thicker than " +
             thick.str() + " voxels in radius: the grid that makes them " + radius.str() +
             " (a volume much larger or smaller than the subject; at most " +
             std::to_string(pipeline::kMaxFittedGrid) + "; docs/ALGORITHMS.md section 1)")
      ->check(auto_or_n)
      ->default_str(grid == kAutoGrid ? "auto" : std::to_string(grid));
}

int sourceGrid(int grid) { return grid == kAutoGrid ? kDefaultGrid : grid; }

std::string describeFit(const pipeline::GridFit& fit) {
  std::ostringstream m;
  m << "auto: ";
  if (!fit.limb_radius) {
    m << "no end limb to measure, grid " << fit.first_grid << " kept";
    return m.str();
  }
  m.precision(2);
  m << std::fixed << "end limbs " << *fit.limb_radius << " voxels in radius at grid "
    << fit.first_grid;
  if (fit.grid == fit.first_grid)
    m << ", kept";
  else
    m << ", made again at grid " << fit.grid;
  return m.str();
}

void addClosingOption(CLI::App& app, int& closing) {
  app.add_option("--closing", closing,
                 "tunnel closing radius in voxels before thinning (default: silhouette and depth "
                 "hulls try 0, 1 and 2 in run, whose hypotheses the model picks among, and 1 in "
                 "hull; clouds 0, the cloud voxelizer closes them itself)")
      ->check(CLI::Range(0, 8));
}

void addThicknessOption(CLI::App& app, double& thickness) {
  app.add_option("--thickness", thickness,
                 "depth and cloud input: how far behind the measured surface a voxel still "
                 "counts as inside, world units (default: the depth rig's per-camera value, else "
                 "the model's: 0.04 for the hand, 0.3 for a body)")
      ->check(CLI::PositiveNumber);
}

void addBoxOption(CLI::App& app, std::string& box) {
  app.add_option("--box", box,
                 "minx,miny,minz,maxx,maxy,maxz: clouds only, keep the points inside and use "
                 "this box as the volume (default: the points' bounding box)");
}

void addDropPlanesOption(CLI::App& app, bool& drop_planes) {
  app.add_flag("--drop-planes", drop_planes,
               "clouds only: drop the room's large planes (floor, walls, ceiling: each at least "
               "5% of the points, within a voxel, with the rest of the scene on one side; at most "
               "6) so that they do not join the subjects, set aside what the edge of a sensor's "
               "view cuts, and voxelise the largest subject left again in a box of its own, at "
               "the full grid; the frame's message says what was dropped and kept");
}

void addPersistenceOption(CLI::App& app, int& persistence) {
  app.add_option("--persistence", persistence,
                 "ACK3p: a curve voxel becomes permanent only after being an isthmus for P "
                 "iterations; prunes short spurious branches of noisy hulls and shortens every "
                 "branch by about P voxels (0: ACK3a)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
}

void addBumpFactorOption(CLI::App& app, double& bump_factor) {
  app.add_option("--bump-factor", bump_factor,
                 "a skeleton branch whose limb (to the hull's surface) is shorter than K times "
                 "the body's radius at its junction is a bump of the hull (a ripple of a noisy "
                 "depth surface, a lump of a visual hull), not a limb: it is removed before "
                 "matching and counted (bumps_pruned); an extremity the tree with its bumps "
                 "puts elsewhere is reported missing. 0 keeps every branch: on real motion the "
                 "rule also removes the stub of an arm along the body and costs more right "
                 "frames than it gives (docs/ALGORITHMS.md section 3); 2 is the measured value")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
}

void addOnCycleOption(CLI::App& app, std::string& on_cycle) {
  app.add_option("--on-cycle", on_cycle,
                 "break: cut skeleton cycles in their thinnest stretch, where the model matches "
                 "best; abort: the paper's behaviour (skeleton_has_cycle)")
      ->check(CLI::IsMember({"break", "abort"}))
      ->capture_default_str();
}

}  // namespace topopose::app
