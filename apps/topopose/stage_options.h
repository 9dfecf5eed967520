// The stage options `topopose run` shares with the stage commands (hull,
// skeletonize, tree): one registration each, so that a flag has one name,
// one help text, one range and one default wherever it appears.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace topopose::pipeline {
struct GridFit;
}

namespace topopose::app {

/** \brief The first grid of `--grid auto` (the default of run and hull):
 * each frame is made at it, and again at a grid fitted to its subject only
 * when its end limbs are too thin or too thick in voxels
 * (pipeline/grid_fit.h). */
constexpr int kDefaultGrid = 100;

/** \brief `--grid auto`: each frame's grid fitted to its subject. */
constexpr int kAutoGrid = 0;

/** \brief --grid: voxels along the longest side of the volume, or auto
 * (kAutoGrid). */
void addGridOption(CLI::App& app, int& grid);
/** \brief The grid a source is set to: `grid`, or for auto its first grid
 * (kDefaultGrid). */
int sourceGrid(int grid);
/** \brief What `--grid auto` did, for a message: "auto: end limbs 2.3
 * voxels in radius at grid 100, kept" (or "made again at grid N", or "no
 * end limb to measure, grid 100 kept"). */
std::string describeFit(const pipeline::GridFit& fit);
/** \brief --closing: the tunnel closing radius in voxels (-1: the default
 * of the input kind, which the help says). */
void addClosingOption(CLI::App& app, int& closing);
/** \brief --thickness: depth and cloud input, how far behind the measured
 * surface a voxel still counts as inside (<= 0: the rig's or the model's). */
void addThicknessOption(CLI::App& app, double& thickness);
/** \brief --box: clouds only, the points kept and the volume. */
void addBoxOption(CLI::App& app, std::string& box);
/** \brief --drop-planes: clouds only, drop the room's large planes first. */
void addDropPlanesOption(CLI::App& app, bool& drop_planes);
/** \brief --persistence: ACK3p persistence (0: ACK3a). */
void addPersistenceOption(CLI::App& app, int& persistence);
/** \brief --bump-factor: skeleton branches shorter than this many radii of
 * the body at their junction are bumps of the hull, removed (0: kept). */
void addBumpFactorOption(CLI::App& app, double& bump_factor);
/** \brief --on-cycle: break (cut the cycles of the skeleton) or abort. */
void addOnCycleOption(CLI::App& app, std::string& on_cycle);

}  // namespace topopose::app
