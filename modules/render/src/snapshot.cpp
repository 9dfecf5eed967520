// Offscreen pictures with plain VTK: one 3D renderer per view (hull,
// skeleton, tree, parts) under a 2D renderer of the same viewport for the
// labels (kept out of the 3D pass so that anti-aliasing does not blur the
// text), plus a full-window 2D layer for the title.
#include "topopose/render/snapshot.h"

#include "topopose/common/error.h"
#include "topopose/common/atomic_file.h"
#include "topopose/render/display.h"

#include <Eigen/Geometry>

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCoordinate.h>
#include <vtkCubeSource.h>
#include <vtkFlyingEdges3D.h>
#include <vtkGlyph3D.h>
#include <vtkImageData.h>
#include <vtkLightKit.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <sstream>

namespace topopose::render {

namespace {

template <class T>
using Ptr = vtkSmartPointer<T>;
template <class T>
Ptr<T> make() {
  return Ptr<T>::New();
}

using Colour = Eigen::Vector3d;

const Colour kHullColour{0.55, 0.68, 0.84};
const Colour kSkeletonColour{0.28, 0.28, 0.32};
const Colour kTreeColour{0.16, 0.33, 0.78};
const Colour kInfiniteEdgeColour{0.62, 0.62, 0.66};
const Colour kTextColour{0.12, 0.12, 0.14};

void setColour(vtkProperty* p, const Colour& c) { p->SetColor(c.x(), c.y(), c.z()); }

// The box everything drawn fits in.
struct Box {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-1e300);
  bool empty() const { return (min.array() > max.array()).any(); }
  void add(const Eigen::Vector3d& p, double r = 0.0) {
    min = min.cwiseMin(p - Eigen::Vector3d::Constant(r));
    max = max.cwiseMax(p + Eigen::Vector3d::Constant(r));
  }
  Eigen::Vector3d centre() const { return 0.5 * (min + max); }
  double diagonal() const { return (max - min).norm(); }
};

void addGrid(Box& box, const VoxelGrid& g) {
  const double h = 0.5 * g.voxelSize();
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g[i]) box.add(g.toWorld(i), h);
}

Box sceneBox(const Scene& s) {
  Box box;
  if (s.hull) addGrid(box, *s.hull);
  if (s.skeleton) addGrid(box, *s.skeleton);
  if (s.tree) {
    for (const auto& v : s.tree->vertices) {
      box.add(v.position);
      if (v.tip) box.add(*v.tip);
    }
  }
  for (const auto& p : s.parts) {
    box.add(p.position);
    box.add(p.skeleton_position);
  }
  if (box.empty()) {
    box.add(Eigen::Vector3d::Zero(), 0.5);
  }
  // A flat or point-like scene still needs a frame.
  const double d = std::max(box.diagonal(), 1e-6);
  const Eigen::Vector3d c = box.centre();
  for (int k = 0; k < 3; ++k) {
    box.min[k] = std::min(box.min[k], c[k] - 0.05 * d);
    box.max[k] = std::max(box.max[k], c[k] + 0.05 * d);
  }
  return box;
}

// The size of the small things (skeleton cubes, tree tubes, balls): a voxel
// when there is a grid, kept within a sensible fraction of the subject.
double detailScale(const Scene& s, const Box& box) {
  const double d = box.diagonal();
  double v = d / 110.0;
  if (s.hull && s.hull->count())
    v = s.hull->voxelSize();
  else if (s.skeleton && s.skeleton->count())
    v = s.skeleton->voxelSize();
  return std::clamp(v, d / 300.0, d / 60.0);
}

// ---------------------------------------------------------------- geometry

Ptr<vtkPolyData> hullSurface(const VoxelGrid& g) {
  // One empty voxel of padding so that the surface closes at the border.
  auto image = make<vtkImageData>();
  image->SetDimensions(g.nx() + 2, g.ny() + 2, g.nz() + 2);
  const Eigen::Vector3d o = g.origin() - Eigen::Vector3d::Constant(g.voxelSize());
  image->SetOrigin(o.x(), o.y(), o.z());
  image->SetSpacing(g.voxelSize(), g.voxelSize(), g.voxelSize());
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* scalars = static_cast<unsigned char*>(image->GetScalarPointer());
  const std::size_t px = static_cast<std::size_t>(g.nx()) + 2;
  const std::size_t py = static_cast<std::size_t>(g.ny()) + 2;
  std::fill(scalars, scalars + px * py * (static_cast<std::size_t>(g.nz()) + 2), 0);
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x)
        if (g.at(x, y, z))
          scalars[(x + 1) + px * ((y + 1) + py * (static_cast<std::size_t>(z) + 1))] = 255;

  auto iso = make<vtkFlyingEdges3D>();
  iso->SetInputData(image);
  iso->SetValue(0, 127.5);
  iso->ComputeNormalsOff();
  iso->ComputeGradientsOff();
  iso->ComputeScalarsOff();
  // The voxel staircase hides the shape: a low-pass smoothing that keeps
  // the volume (Taubin's windowed sinc) gives the surface a researcher
  // expects from a hull.
  auto smooth = make<vtkWindowedSincPolyDataFilter>();
  smooth->SetInputConnection(iso->GetOutputPort());
  smooth->SetNumberOfIterations(15);
  smooth->SetPassBand(0.08);
  smooth->NormalizeCoordinatesOn();
  smooth->BoundarySmoothingOff();
  smooth->FeatureEdgeSmoothingOff();
  smooth->NonManifoldSmoothingOn();
  auto normals = make<vtkPolyDataNormals>();
  normals->SetInputConnection(smooth->GetOutputPort());
  normals->SplittingOff();
  normals->ConsistencyOn();
  normals->Update();
  return normals->GetOutput();
}

// Cubes at the occupied voxels (only those with an empty 6-neighbour when
// `surface_only`, which look the same and are far fewer).
Ptr<vtkPolyData> voxelCubes(const VoxelGrid& g, double fraction, bool surface_only) {
  auto points = make<vtkPoints>();
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) {
        if (!g.at(x, y, z)) continue;
        if (surface_only && g.get(x - 1, y, z) && g.get(x + 1, y, z) && g.get(x, y - 1, z) &&
            g.get(x, y + 1, z) && g.get(x, y, z - 1) && g.get(x, y, z + 1))
          continue;
        const Eigen::Vector3d p = g.toWorld(Eigen::Vector3i(x, y, z));
        points->InsertNextPoint(p.x(), p.y(), p.z());
      }
  auto input = make<vtkPolyData>();
  input->SetPoints(points);
  auto cube = make<vtkCubeSource>();
  const double side = fraction * g.voxelSize();
  cube->SetXLength(side);
  cube->SetYLength(side);
  cube->SetZLength(side);
  auto glyph = make<vtkGlyph3D>();
  glyph->SetInputData(input);
  glyph->SetSourceConnection(cube->GetOutputPort());
  glyph->ScalingOff();
  glyph->OrientOff();
  glyph->Update();
  return glyph->GetOutput();
}

Ptr<vtkPolyData> balls(const std::vector<Eigen::Vector3d>& centres, double radius) {
  auto points = make<vtkPoints>();
  for (const auto& c : centres) points->InsertNextPoint(c.x(), c.y(), c.z());
  auto input = make<vtkPolyData>();
  input->SetPoints(points);
  auto sphere = make<vtkSphereSource>();
  sphere->SetRadius(radius);
  sphere->SetThetaResolution(20);
  sphere->SetPhiResolution(14);
  auto glyph = make<vtkGlyph3D>();
  glyph->SetInputData(input);
  glyph->SetSourceConnection(sphere->GetOutputPort());
  glyph->ScalingOff();
  glyph->OrientOff();
  glyph->Update();
  return glyph->GetOutput();
}

Ptr<vtkPolyData> tubes(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& segments,
                       double radius) {
  auto points = make<vtkPoints>();
  auto lines = make<vtkCellArray>();
  for (const auto& [a, b] : segments) {
    if ((a - b).norm() < 1e-12) continue;  // a tube filter cannot orient a null segment
    const vtkIdType ia = points->InsertNextPoint(a.x(), a.y(), a.z());
    const vtkIdType ib = points->InsertNextPoint(b.x(), b.y(), b.z());
    const vtkIdType ids[2] = {ia, ib};
    lines->InsertNextCell(2, ids);
  }
  auto input = make<vtkPolyData>();
  input->SetPoints(points);
  input->SetLines(lines);
  auto tube = make<vtkTubeFilter>();
  tube->SetInputData(input);
  tube->SetRadius(radius);
  tube->SetNumberOfSides(12);
  tube->CappingOn();
  tube->Update();
  return tube->GetOutput();
}

Ptr<vtkActor> actorOf(vtkPolyData* data, const Colour& colour, double opacity = 1.0,
                      double specular = 0.2) {
  auto mapper = make<vtkPolyDataMapper>();
  mapper->SetInputData(data);
  mapper->ScalarVisibilityOff();
  auto actor = make<vtkActor>();
  actor->SetMapper(mapper);
  setColour(actor->GetProperty(), colour);
  actor->GetProperty()->SetOpacity(opacity);
  actor->GetProperty()->SetSpecular(specular);
  actor->GetProperty()->SetSpecularPower(25.0);
  return actor;
}

// The 3D props of a scene, built once and shared by every view.
struct Props {
  std::vector<Ptr<vtkActor>> actors;
};

Props buildProps(const Scene& s, const SnapshotOptions& o, double scale) {
  Props props;
  if (s.hull && s.hull->count() && o.hull_opacity > 0.0) {
    auto data = o.hull_as_voxels ? voxelCubes(*s.hull, 0.96, true) : hullSurface(*s.hull);
    auto actor = actorOf(data, kHullColour, std::min(o.hull_opacity, 1.0), 0.1);
    // The hull is a veil: lit but without shiny spots that hide the inside.
    actor->GetProperty()->SetDiffuse(0.8);
    actor->GetProperty()->SetAmbient(0.2);
    props.actors.push_back(actor);
  }
  if (s.skeleton && s.skeleton->count())
    props.actors.push_back(actorOf(voxelCubes(*s.skeleton, 0.85, false), kSkeletonColour));
  if (s.tree && !s.tree->vertices.empty()) {
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> finite, infinite;
    const auto& vs = s.tree->vertices;
    for (const auto& e : s.tree->edges) {
      if (e.a < 0 || e.b < 0 || e.a >= static_cast<int>(vs.size()) ||
          e.b >= static_cast<int>(vs.size()))
        continue;
      (e.infinite ? infinite : finite).emplace_back(vs[e.a].position, vs[e.b].position);
    }
    if (!finite.empty()) props.actors.push_back(actorOf(tubes(finite, 0.45 * scale), kTreeColour));
    if (!infinite.empty())
      props.actors.push_back(actorOf(tubes(infinite, 0.3 * scale), kInfiniteEdgeColour));
    std::vector<Eigen::Vector3d> junctions, others;
    for (const auto& v : vs)
      (v.kind == VertexKind::Junction ? junctions : others).push_back(v.position);
    if (!junctions.empty())
      props.actors.push_back(actorOf(balls(junctions, 1.3 * scale), kTreeColour, 1.0, 0.4));
    if (!others.empty())
      props.actors.push_back(actorOf(balls(others, 0.9 * scale), kTreeColour, 1.0, 0.4));
  }
  for (const auto& p : s.parts) {
    const Colour c = partColour(p.name);
    props.actors.push_back(actorOf(balls({p.position}, 2.0 * scale), c, 1.0, 0.5));
    // Where the matched tree vertex is, when the part sits elsewhere (a limb
    // tip on the hull beyond the skeleton's end).
    if ((p.position - p.skeleton_position).norm() > 1.5 * scale)
      props.actors.push_back(actorOf(tubes({{p.position, p.skeleton_position}}, 0.25 * scale), c));
  }
  return props;
}

// ------------------------------------------------------------------- views

struct View {
  std::string name;
  Eigen::Vector3d dir;  ///< the direction the camera looks along
  Eigen::Vector3d up;   ///< up in the picture
  Eigen::Vector3d right() const { return dir.cross(up).normalized(); }
};

View makeView(const std::string& name, const Eigen::Vector3d& world_up) {
  Eigen::Vector3d u = world_up.norm() > 1e-12 ? world_up.normalized() : Eigen::Vector3d::UnitZ();
  // World x to the right when it is horizontal enough, else world y.
  Eigen::Vector3d r = Eigen::Vector3d::UnitX() - u.x() * u;
  if (r.norm() < 1e-3) r = Eigen::Vector3d::UnitY() - u.y() * u;
  r.normalize();
  const Eigen::Vector3d fwd = u.cross(r);  // so that fwd x u = r
  if (name == "front") return {name, fwd, u};
  if (name == "back") return {name, -fwd, u};
  if (name == "side") return {name, -r, u};
  return {"top", -u, fwd};  // "top", looking down, the front camera's far side up
}

struct Viewport {
  double x0, y0, x1, y1;  ///< normalised, VTK's convention (y up)
};

std::vector<Viewport> layout(std::size_t n) {
  if (n <= 1) return {{0, 0, 1, 1}};
  if (n == 2) return {{0, 0, 0.5, 1}, {0.5, 0, 1, 1}};
  std::vector<Viewport> v = {{0, 0.5, 0.5, 1}, {0.5, 0.5, 1, 1}, {0, 0, 0.5, 0.5}, {0.5, 0, 1, 0.5}};
  v.resize(n);
  return v;
}

Ptr<vtkTextActor> textAt(const std::string& text, double x, double y, int size, const Colour& c,
                         bool bold, int hjust, int vjust) {
  auto actor = make<vtkTextActor>();
  actor->SetInput(text.c_str());
  actor->GetPositionCoordinate()->SetCoordinateSystemToDisplay();
  actor->SetPosition(x, y);
  vtkTextProperty* tp = actor->GetTextProperty();
  tp->SetFontFamilyToArial();
  tp->SetFontSize(size);
  tp->SetBold(bold);
  tp->SetColor(c.x(), c.y(), c.z());
  tp->SetJustification(hjust);
  tp->SetVerticalJustification(vjust);
  return actor;
}

Ptr<vtkActor2D> polyline2D(const std::vector<Eigen::Vector2d>& pts, const Colour& c, double width) {
  auto points = make<vtkPoints>();
  auto lines = make<vtkCellArray>();
  lines->InsertNextCell(static_cast<vtkIdType>(pts.size()));
  for (const auto& p : pts) lines->InsertCellPoint(points->InsertNextPoint(p.x(), p.y(), 0.0));
  auto data = make<vtkPolyData>();
  data->SetPoints(points);
  data->SetLines(lines);
  auto coord = make<vtkCoordinate>();
  coord->SetCoordinateSystemToDisplay();
  auto mapper = make<vtkPolyDataMapper2D>();
  mapper->SetInputData(data);
  mapper->SetTransformCoordinate(coord);
  auto actor = make<vtkActor2D>();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(c.x(), c.y(), c.z());
  actor->GetProperty()->SetLineWidth(static_cast<float>(width));
  return actor;
}

struct Rect {
  double x0, y0, x1, y1;
  bool overlaps(const Rect& o, double gap) const {
    return x0 < o.x1 + gap && o.x0 < x1 + gap && y0 < o.y1 + gap && o.y0 < y1 + gap;
  }
};

// Names next to the parts' balls, on the side away from the subject's
// centre, pushed apart when they would overlap, with a leader line each.
// `focal` is the camera's focal point (shown at the viewport's centre),
// `centre` the subject's.
void addLabels(vtkRenderer* overlay, const Scene& s, const View& view, const Eigen::Vector3d& focal,
               const Eigen::Vector3d& centre, double parallel_scale,
               const Eigen::Vector2d& vp_origin, const Eigen::Vector2d& vp_size, double scale,
               int font) {
  const Eigen::Vector3d right = view.right();
  const double px_per_unit = 0.5 * vp_size.y() / parallel_scale;
  auto toDisplay = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - focal;
    return Eigen::Vector2d(vp_origin.x() + 0.5 * vp_size.x() + px_per_unit * d.dot(right),
                           vp_origin.y() + 0.5 * vp_size.y() + px_per_unit * d.dot(view.up));
  };
  const Eigen::Vector2d c = toDisplay(centre);
  const double ball_px = 2.0 * scale * px_per_unit;
  const double gap = std::max(0.9 * font, ball_px + 0.5 * font);
  const double h = 1.35 * font + 4;

  struct Label {
    const LabelledPart* part;
    Eigen::Vector2d at;  ///< the ball, in display pixels
    int side;            ///< +1: text to the right of the ball
    Rect box;
  };
  std::vector<Label> labels;
  for (const auto& p : s.parts) {
    Label l{&p, toDisplay(p.position), 0, {}};
    l.side = l.at.x() >= c.x() ? 1 : -1;
    const double w = 0.62 * font * static_cast<double>(p.name.size()) + 8;
    const double x = l.at.x() + l.side * gap;
    l.box = l.side > 0 ? Rect{x, l.at.y() - 0.5 * h, x + w, l.at.y() + 0.5 * h}
                       : Rect{x - w, l.at.y() - 0.5 * h, x, l.at.y() + 0.5 * h};
    labels.push_back(l);
  }
  std::sort(labels.begin(), labels.end(),
            [](const Label& a, const Label& b) { return a.at.y() > b.at.y(); });
  std::vector<Rect> placed;
  for (auto& l : labels) {
    // Keep inside the viewport, then move down past the labels above.
    const double dx = std::max(0.0, vp_origin.x() + 2 - l.box.x0) -
                      std::max(0.0, l.box.x1 - (vp_origin.x() + vp_size.x() - 2));
    l.box.x0 += dx;
    l.box.x1 += dx;
    for (int guard = 0; guard < 64; ++guard) {
      bool moved = false;
      for (const auto& r : placed) {
        if (l.box.overlaps(r, 2.0)) {
          const double down = l.box.y1 - r.y0 + 3.0;
          l.box.y0 -= down;
          l.box.y1 -= down;
          moved = true;
        }
      }
      if (!moved) break;
    }
    placed.push_back(l.box);
  }
  for (const auto& l : labels) {
    const Colour colour = partColour(l.part->name);
    const Colour dark = 0.6 * colour;  // readable on the light background
    const double ty = 0.5 * (l.box.y0 + l.box.y1);
    const double tx = l.side > 0 ? l.box.x0 + 4 : l.box.x1 - 4;
    const Eigen::Vector2d from = l.at + l.side * Eigen::Vector2d(ball_px, 0.0);
    overlay->AddActor2D(polyline2D({from, Eigen::Vector2d(l.side > 0 ? l.box.x0 : l.box.x1, ty)},
                                   colour, 1.5));
    auto text = textAt(l.part->name, tx, ty, font, dark, true,
                       l.side > 0 ? VTK_TEXT_LEFT : VTK_TEXT_RIGHT, VTK_TEXT_CENTERED);
    vtkTextProperty* tp = text->GetTextProperty();
    tp->SetBackgroundColor(1.0, 1.0, 1.0);
    tp->SetBackgroundOpacity(0.8);
    tp->SetFrame(true);
    tp->SetFrameColor(colour.x(), colour.y(), colour.z());
    tp->SetFrameWidth(1);
    overlay->AddActor2D(text);
  }
}

std::mutex& renderMutex() {
  static std::mutex m;
  return m;
}

// The views a picture asks for (at most 4), its size checked.
std::vector<std::string> requestedViews(const SnapshotOptions& options) {
  if (options.width < 16 || options.height < 16 || options.width > 8192 || options.height > 8192)
    throw InputError("picture size " + std::to_string(options.width) + "x" +
                     std::to_string(options.height) + " is out of range (16 to 8192 pixels a side)");
  std::vector<std::string> views;
  for (const auto& v : options.views) {
    const auto some = parseViews(v);
    views.insert(views.end(), some.begin(), some.end());
  }
  if (views.size() > 4) throw InputError("at most 4 views in one picture");
  return views;
}

// An offscreen window on the process's display.
vtkSmartPointer<vtkRenderWindow> offscreenWindow(const DisplayGuard& display,
                                                 const SnapshotOptions& options) {
  auto window = make<vtkRenderWindow>();
  // The process's shared connection: VTK would otherwise open and close
  // its own, loading and unloading the GL driver for every picture.
  window->SetDisplayId(display.connection());
  window->SetOffScreenRendering(1);
  window->SetSize(options.width, options.height);
  window->SetNumberOfLayers(2);
  window->SetMultiSamples(0);  // depth peeling needs single-sample buffers
  window->SetAlphaBitPlanes(1);
  if (!window->SupportsOpenGL())
    throw InputError("cannot render: display " + display.display() +
                     " has no usable OpenGL; install Mesa's software GL: apt-get install "
                     "libgl1-mesa-dri libglx-mesa0");
  return window;
}

// The title's lines and font size.
struct TitleLayout {
  int font = 0;
  int lines = 0;
  std::string text;  // the title broken into lines that fit the width
};

TitleLayout titleLayout(const std::string& title, const SnapshotOptions& options) {
  TitleLayout t;
  t.font =
      std::clamp(static_cast<int>(std::lround(std::min(options.width, options.height) * 0.026)),
                 11, 48);
  // Every line must fit the width (about 0.62 em per character of bold
  // Arial): a long first line shrinks the font, down to a readable 11 px;
  // beyond, and for a long message, the lines are broken at spaces (a
  // shrunk font, down to 8 px, keeps them to six or fewer).
  std::size_t first = 0;
  {
    std::stringstream lines(title);
    std::string line;
    if (std::getline(lines, line)) first = line.size();
  }
  auto fits = [&](int font) {
    return static_cast<std::size_t>(
        std::max(1.0, (options.width - 24) / (0.62 * static_cast<double>(font))));
  };
  if (first > fits(t.font))
    t.font = std::clamp(static_cast<int>(t.font * static_cast<double>(fits(t.font)) /
                                         static_cast<double>(first)),
                        11, t.font);
  auto layout = [&] {
    t.text = wrapLines(title, fits(t.font));
    t.lines = static_cast<int>(std::count(t.text.begin(), t.text.end(), '\n')) + (t.text.empty() ? 0 : 1);
  };
  layout();
  while (t.lines > 6 && t.font > 8) {
    --t.font;
    layout();
  }
  return t;
}

// One view of the picture in its viewport: the subject's renderer, fitted
// to the scene's box, and the overlay of its labels and name.
void addView(vtkRenderWindow* window, const Scene& scene, const SnapshotOptions& options,
             const Props& props, const Box& box, double scale, const TitleLayout& title,
             const View& view, const Viewport& vp, bool first) {
  const Eigen::Vector2d origin(vp.x0 * options.width, vp.y0 * options.height);
  const Eigen::Vector2d size((vp.x1 - vp.x0) * options.width, (vp.y1 - vp.y0) * options.height);

  auto renderer = make<vtkRenderer>();
  renderer->SetViewport(vp.x0, vp.y0, vp.x1, vp.y1);
  renderer->SetBackground(options.background.x(), options.background.y(),
                          options.background.z());
  renderer->SetUseDepthPeeling(1);
  renderer->SetMaximumNumberOfPeels(4);
  renderer->SetOcclusionRatio(0.02);
  renderer->SetUseFXAA(true);
  for (const auto& a : props.actors) renderer->AddActor(a);
  auto lights = make<vtkLightKit>();
  lights->AddLightsToRenderer(renderer);

  const int font = std::clamp(static_cast<int>(std::lround(std::min(size.x(), size.y()) * 0.03)),
                              10, 40);
  const int name_font = std::max(10, font * 4 / 5);
  // Bands kept free of the subject: the title on top (views of the top
  // row), the view's name at the bottom.
  const double top_band = vp.y1 >= 1.0 && title.lines ? title.lines * 1.3 * title.font + 10 : 0.0;
  const double bottom_band = 1.4 * name_font + 6;
  const double content_h = std::max(0.3 * size.y(), size.y() - top_band - bottom_band);

  // Orthographic, fitted to the box as this view sees it, with room for
  // the labels around the subject.
  const Eigen::Vector3d centre = box.centre();
  const Eigen::Vector3d right = view.right();
  double half_w = 0.0, half_h = 0.0;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner((k & 1) ? box.max.x() : box.min.x(),
                                 (k & 2) ? box.max.y() : box.min.y(),
                                 (k & 4) ? box.max.z() : box.min.z());
    half_w = std::max(half_w, std::abs((corner - centre).dot(right)));
    half_h = std::max(half_h, std::abs((corner - centre).dot(view.up)));
  }
  // Parallel scale = half the viewport's height in world units; the box
  // must fit the content band's height and the viewport's width.
  const double parallel_scale = std::max(
      {half_h * 1.1 * size.y() / content_h, half_w * 1.3 * size.y() / size.x(), 1e-9});
  // Shift the camera so that the box's centre is the content band's centre.
  const double px_per_unit = 0.5 * size.y() / parallel_scale;
  const Eigen::Vector3d focal = centre - view.up * (0.5 * (bottom_band - top_band) / px_per_unit);
  vtkCamera* cam = renderer->GetActiveCamera();
  cam->ParallelProjectionOn();
  const double dist = 3.0 * box.diagonal() + 1.0;
  const Eigen::Vector3d eye = focal - dist * view.dir;
  cam->SetFocalPoint(focal.x(), focal.y(), focal.z());
  cam->SetPosition(eye.x(), eye.y(), eye.z());
  cam->SetViewUp(view.up.x(), view.up.y(), view.up.z());
  cam->SetParallelScale(parallel_scale);
  renderer->ResetCameraClippingRange();
  window->AddRenderer(renderer);

  auto overlay = make<vtkRenderer>();
  overlay->SetLayer(1);
  overlay->SetViewport(vp.x0, vp.y0, vp.x1, vp.y1);
  overlay->InteractiveOff();
  if (options.labels)
    addLabels(overlay, scene, view, focal, centre, parallel_scale, origin, size, scale, font);
  // The view's name at the bottom centre, clear of the corners.
  overlay->AddActor2D(textAt(view.name + " view", origin.x() + 0.5 * size.x(), origin.y() + 4,
                             name_font, Colour(0.45, 0.45, 0.5), false,
                             VTK_TEXT_CENTERED, VTK_TEXT_BOTTOM));
  if (!first) {
    // A thin rule between the views of a mosaic: the left and top edges of
    // the views after the first.
    const double x0 = origin.x() + 0.5, y1 = origin.y() + size.y() - 0.5;
    if (vp.x0 > 0.0)
      overlay->AddActor2D(polyline2D({{x0, origin.y()}, {x0, y1}}, Colour(0.8, 0.8, 0.8), 1.0));
    if (vp.y1 < 1.0)
      overlay->AddActor2D(polyline2D({{origin.x(), y1}, {origin.x() + size.x(), y1}},
                                     Colour(0.8, 0.8, 0.8), 1.0));
  }
  window->AddRenderer(overlay);
}

// The window's pixels as a PNG, written atomically.
void writePng(vtkRenderWindow* window, const std::string& png_path) {
  auto grab = make<vtkWindowToImageFilter>();
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();

  writeAtomicWith(png_path, [&](const std::string& tmp) {
    auto writer = make<vtkPNGWriter>();
    writer->SetInputConnection(grab->GetOutputPort());
    writer->SetFileName(tmp.c_str());
    writer->Write();
    if (writer->GetErrorCode() != 0)
      throw InputError(png_path + ": cannot write the picture (VTK error code " +
                       std::to_string(writer->GetErrorCode()) + ")");
  });
}

}  // namespace

void renderSnapshot(const Scene& scene, const SnapshotOptions& options,
                    const std::string& png_path) {
  const std::vector<std::string> views = requestedViews(options);

  std::lock_guard<std::mutex> lock(renderMutex());
  DisplayGuard display;  // before any render window: VTK aborts without a display

  const Box box = sceneBox(scene);
  const double scale = detailScale(scene, box);
  const Props props = buildProps(scene, options, scale);
  auto window = offscreenWindow(display, options);
  const auto ports = layout(views.size());
  const TitleLayout title = titleLayout(scene.title, options);
  for (std::size_t i = 0; i < views.size(); ++i)
    addView(window, scene, options, props, box, scale, title, makeView(views[i], scene.up),
            ports[i], i == 0);

  auto title_layer = make<vtkRenderer>();
  title_layer->SetLayer(1);
  title_layer->InteractiveOff();
  if (!scene.title.empty()) {
    title_layer->AddActor2D(textAt(title.text, 10, options.height - 8, title.font, kTextColour,
                                   true, VTK_TEXT_LEFT, VTK_TEXT_TOP));
  }
  window->AddRenderer(title_layer);

  window->Render();
  writePng(window, png_path);
}

}  // namespace topopose::render
