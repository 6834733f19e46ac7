#include "drivers/sim/random_scenes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <sstream>

#include "core/common/params.h"
#include "core/common/random.h"

namespace parallax::sim {
namespace {

// Draws from the raw 64-bit stream: the standard distributions differ between libraries.
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * hashToUnit(rng_()); }
  int integer(int lo, int hi) { return lo + static_cast<int>(rng_() % static_cast<std::uint64_t>(hi - lo + 1)); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  Vec3 colour(double lo, double hi) {
    const double r = uniform(lo, hi), g = uniform(lo, hi), b = uniform(lo, hi);
    return Vec3(std::round(r * 100) / 100, std::round(g * 100) / 100, std::round(b * 100) / 100);
  }

 private:
  Rng rng_;
};

// Two decimals: the files stay readable and the geometry is what the comment says.
double round2(double v) { return std::round(v * 100.0) / 100.0; }

// The ground plan of what stands on the floor, for placing the next thing.
struct Rect {
  double x0, y0, x1, y1;
  Rect grown(double g) const { return {x0 - g, y0 - g, x1 + g, y1 + g}; }
  bool overlaps(const Rect& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  bool inside(const Rect& o) const { return x0 >= o.x0 && y0 >= o.y0 && x1 <= o.x1 && y1 <= o.y1; }
};

class FloorPlan {
 public:
  explicit FloorPlan(Rect area) : area_(area) {}
  /// Clear of everything by `gap`, and `gap` inside the area's walls.
  bool isFree(const Rect& r, double gap) const {
    if (!r.inside(area_.grown(-gap))) return false;
    const Rect g = r.grown(gap);
    for (const Rect& o : taken_)
      if (g.overlaps(o)) return false;
    return true;
  }
  void take(const Rect& r) { taken_.push_back(r); }
  const Rect& area() const { return area_; }

  /// A rectangle of the given size at a random free place (nullopt after `attempts` misses).
  std::optional<Rect> place(Draw& draw, double sx, double sy, double gap, int attempts = 300) {
    for (int i = 0; i < attempts; ++i) {
      const double x = round2(draw.uniform(area_.x0, area_.x1 - sx)), y = round2(draw.uniform(area_.y0, area_.y1 - sy));
      const Rect r{x, y, x + sx, y + sy};
      if (isFree(r, gap)) {
        take(r);
        return r;
      }
    }
    return std::nullopt;
  }

 private:
  Rect area_;
  std::vector<Rect> taken_;
};

// A straight wall from `from` to `to` along x (or y) with openings; each opening is a
// passage, with a lintel above it when `lintel_to_m` is above the opening.
struct WallSpec {
  bool along_x;
  double at;        // y of a wall along x, x of a wall along y (its centre line)
  double from, to;  // extent along its axis
  double thickness_m, height_m;
  double lintel_to_m;  // the lintel over an opening reaches this height (0: none)
};

void addWall(MeshBuilder& m, FloorPlan& plan, const WallSpec& w, std::vector<std::pair<double, Passage>>& openings,
             std::vector<Passage>& passages, double approach_m) {
  std::sort(openings.begin(), openings.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const double h = 0.5 * w.thickness_m;
  auto block = [&](double a0, double a1, double z0, double z1) {
    if (a1 - a0 < 1e-6 || z1 - z0 < 1e-6) return;
    if (w.along_x) m.box(Vec3(a0, w.at - h, z0), Vec3(a1, w.at + h, z1));
    else m.box(Vec3(w.at - h, a0, z0), Vec3(w.at + h, a1, z1));
  };
  auto rect = [&](double a0, double a1, double across) {
    return w.along_x ? Rect{a0, w.at - across, a1, w.at + across} : Rect{w.at - across, a0, w.at + across, a1};
  };
  double cursor = w.from;
  for (auto& [centre, p] : openings) {
    const double a0 = centre - 0.5 * p.width_m, a1 = centre + 0.5 * p.width_m;
    block(cursor, a0, 0.0, w.height_m);
    plan.take(rect(cursor, a0, h));
    block(a0, a1, p.height_m, w.lintel_to_m);
    // Nothing may stand in front of the opening on either side.
    plan.take(rect(a0 - 0.3, a1 + 0.3, approach_m));
    p.centre = w.along_x ? Vec3(centre, w.at, 0.0) : Vec3(w.at, centre, 0.0);
    p.wall_along_x = w.along_x;
    passages.push_back(p);
    cursor = a1;
  }
  block(cursor, w.to, 0.0, w.height_m);
  plan.take(rect(cursor, w.to, h));
}

// Opening centres along [from, to]: each `width` wide, `edge` from the ends, `spacing` apart.
std::vector<double> openingCentres(Draw& draw, int count, double from, double to, double width, double edge, double spacing) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    std::vector<double> c;
    for (int i = 0; i < count; ++i) c.push_back(round2(draw.uniform(from + edge + 0.5 * width, to - edge - 0.5 * width)));
    std::sort(c.begin(), c.end());
    bool ok = true;
    for (std::size_t i = 1; i < c.size(); ++i) ok = ok && c[i] - c[i - 1] >= spacing + width;
    if (ok) return c;
  }
  return {round2(0.5 * (from + to))};
}

// Where a second wall may meet the first: clear of the first wall's openings by their
// approach depth (nullopt when no such place was drawn).
std::optional<double> junctionAwayFrom(Draw& draw, double lo, double hi, const std::vector<double>& openings, double clearance) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const double at = round2(draw.uniform(lo, hi));
    if (std::all_of(openings.begin(), openings.end(), [&](double c) { return std::abs(at - c) >= clearance; })) return at;
  }
  return std::nullopt;
}

// Three starts at flight height in free space, 1.5 m apart (a fleet keeps 1 m between drones).
std::vector<std::vector<double>> placeStarts(Draw& draw, const FloorPlan& plan, double z, double clearance) {
  const Rect& a = plan.area();
  for (int attempt = 0; attempt < 2000; ++attempt) {
    const double x = round2(draw.uniform(a.x0 + 1.0, a.x1 - 1.0)), y = round2(draw.uniform(a.y0 + 1.0, a.y1 - 1.0));
    const double heading = draw.uniform(-std::numbers::pi, std::numbers::pi);
    std::vector<std::vector<double>> starts;
    for (int k = 0; k < 3; ++k) {
      // The first, then beside it to the left and right of its heading.
      const double side = k == 0 ? 0.0 : (k == 1 ? 1.5 : -1.5);
      const double sx = round2(x - side * std::sin(heading)), sy = round2(y + side * std::cos(heading));
      if (!plan.isFree({sx - 0.01, sy - 0.01, sx + 0.01, sy + 0.01}, clearance)) break;
      starts.push_back({sx, sy, z, round2(heading)});
    }
    if (starts.size() == 3) return starts;
  }
  throw FileError("random scene: no free place for the starts (the generator's layout is too full)");
}

// A shelf row along x: posts, boards, a back panel and goods on the boards.
void addShelf(ScenePart& frame, ScenePart& goods, Draw& draw, const Rect& r, double height) {
  const int bays = std::max(1, static_cast<int>(std::round((r.x1 - r.x0) / 1.8)));
  const double post = 0.08;
  for (int b = 0; b <= bays; ++b) {
    const double x = std::min(r.x1 - post, r.x0 + b * (r.x1 - r.x0) / bays);
    frame.mesh.box(Vec3(x, r.y0, 0), Vec3(x + post, r.y0 + post, height));
    frame.mesh.box(Vec3(x, r.y1 - post, 0), Vec3(x + post, r.y1, height));
  }
  const double ym = 0.5 * (r.y0 + r.y1);
  frame.mesh.box(Vec3(r.x0, ym - 0.02, 0.1), Vec3(r.x1, ym + 0.02, height));  // back panel
  const double step = draw.uniform(0.55, 0.8);
  for (double z = 0.1; z < height - 0.05; z += step) {
    frame.mesh.box(Vec3(r.x0, r.y0, z), Vec3(r.x1, r.y1, z + 0.04));
    for (double x = r.x0 + 0.1; x + 0.5 < r.x1; x += draw.uniform(0.6, 1.0)) {
      if (draw.chance(0.4)) continue;
      const double top = std::min(z + 0.04 + draw.uniform(0.2, 0.45), height);
      for (const double side : {-1.0, 1.0}) {
        if (draw.chance(0.3)) continue;
        const double y0 = side < 0 ? r.y0 + 0.05 : ym + 0.04, y1 = side < 0 ? ym - 0.04 : r.y1 - 0.05;
        goods.mesh.box(Vec3(x, y0, z + 0.04), Vec3(x + draw.uniform(0.3, 0.5), y1, top));
      }
    }
  }
}

std::string describe(const char* what, const Vec3& lo, const Vec3& hi) {
  char text[160];
  std::snprintf(text, sizeof text, "%s x %.2f..%.2f, y %.2f..%.2f, z %.2f..%.2f", what, lo.x(), hi.x(), lo.y(), hi.y(), lo.z(),
                hi.z());
  return text;
}

std::string describePassages(const std::vector<Passage>& passages, const char* what) {
  std::ostringstream s;
  for (const Passage& p : passages) {
    char text[160];
    std::snprintf(text, sizeof text, "%s %.2f m wide, %.2f m high at (%.2f, %.2f) in a wall along %s\n", what, p.width_m,
                  p.height_m, p.centre.x(), p.centre.y(), p.wall_along_x ? "x" : "y");
    s << text;
  }
  return s.str();
}

RandomScene indoor(std::uint64_t seed) {
  Draw draw(deriveSeed(seed, "random-scene-indoor"));
  RandomScene out;
  const double L = round2(draw.uniform(14.0, 20.0)), W = round2(draw.uniform(9.0, 13.0));
  const double ceiling = round2(draw.uniform(2.6, 3.3));
  SceneFiles& s = out.files;
  s.box_min = Vec3::Zero();
  s.box_max = Vec3(L, W, round2(ceiling - 0.3));
  FloorPlan plan({0.0, 0.0, L, W});

  ScenePart floor{"floor.obj", "rich", draw.colour(0.4, 0.55), {}};
  floor.mesh.groundQuad(-0.3, -0.3, L + 0.3, W + 0.3);
  ScenePart shell{"shell.obj", "rich", draw.colour(0.6, 0.8), {}};
  addPerimeter(shell.mesh, 0, 0, L, W, ceiling + 0.2, 0.3);
  shell.mesh.box(Vec3(-0.3, -0.3, ceiling), Vec3(L + 0.3, W + 0.3, ceiling + 0.2));  // the ceiling

  // Inner walls to the ceiling: one across the hall, and often a second splitting one side.
  ScenePart walls{"inner_walls.obj", "rich", draw.colour(0.55, 0.75), {}};
  auto door = [&] {
    Passage p;
    p.width_m = round2(draw.uniform(1.0, 1.2));
    p.height_m = round2(std::min(draw.uniform(2.0, 2.2), ceiling - 0.3));
    return p;
  };
  const double xa = round2(draw.uniform(0.4 * L, 0.6 * L));
  const std::vector<double> doors_a = openingCentres(draw, draw.integer(1, 2), 0.0, W, 1.2, 0.8, 2.5);
  {
    std::vector<std::pair<double, Passage>> openings;
    for (double c : doors_a) openings.push_back({c, door()});
    addWall(walls.mesh, plan, {false, xa, 0.0, W, 0.2, ceiling, ceiling}, openings, out.passages, 1.6);
  }
  const bool second_wall = draw.chance(0.6);
  const bool west = draw.chance(0.5);
  if (const auto at = junctionAwayFrom(draw, 0.4 * W, 0.6 * W, doors_a, 2.2); second_wall && at) {
    const double yb = *at;
    const double from = west ? 0.0 : xa + 0.1, to = west ? xa - 0.1 : L;
    std::vector<std::pair<double, Passage>> openings;
    for (double c : openingCentres(draw, 1, from, to, 1.2, 0.8, 2.5)) openings.push_back({c, door()});
    addWall(walls.mesh, plan, {true, yb, from, to, 0.2, ceiling, ceiling}, openings, out.passages, 1.6);
  }

  std::ostringstream comment;
  comment << "Random indoor hall (seed " << seed << "), " << L << " x " << W << " m, ceiling at " << ceiling << " m.\n"
          << describePassages(out.passages, "doorway");

  // Rows of shelves with aisles between them.
  ScenePart shelves{"shelves.obj", "rich", draw.colour(0.2, 0.5), {}};
  ScenePart goods{"goods.obj", "rich", draw.colour(0.45, 0.75), {}};
  const int groups = draw.integer(1, 2);
  for (int g = 0; g < groups; ++g) {
    const int rows = draw.integer(2, 3);
    const double length = round2(draw.uniform(3.0, 6.0)), depth = round2(draw.uniform(0.5, 0.9));
    const double aisle = round2(draw.uniform(1.4, 2.0));
    const double height = round2(draw.chance(0.25) ? ceiling : draw.uniform(1.2, ceiling - 0.4));
    const auto block = plan.place(draw, length, rows * depth + (rows - 1) * aisle, kMinGapM);
    if (!block) continue;
    for (int r = 0; r < rows; ++r) {
      const double y0 = block->y0 + r * (depth + aisle);
      addShelf(shelves, goods, draw, {block->x0, y0, block->x1, y0 + depth}, height);
    }
    comment << describe("shelf rows:", Vec3(block->x0, block->y0, 0), Vec3(block->x1, block->y1, height)) << '\n';
  }

  ScenePart obstacles{"obstacles.obj", "rich", draw.colour(0.45, 0.7), {}};
  for (int i = 0, n = draw.integer(1, 4); i < n; ++i) {  // columns to the ceiling
    const double side = round2(draw.uniform(0.3, 0.5));
    if (const auto r = plan.place(draw, side, side, kMinGapM)) obstacles.mesh.box(Vec3(r->x0, r->y0, 0), Vec3(r->x1, r->y1, ceiling));
  }
  for (int i = 0, n = draw.integer(3, 8); i < n; ++i) {  // crates, 0.3-1.8 m
    const double sx = round2(draw.uniform(0.4, 1.2)), sy = round2(draw.uniform(0.4, 1.2));
    const double h = round2(i == 0 ? draw.uniform(0.3, 0.5) : draw.uniform(0.3, 1.8));
    if (const auto r = plan.place(draw, sx, sy, kMinGapM)) obstacles.mesh.box(Vec3(r->x0, r->y0, 0), Vec3(r->x1, r->y1, h));
  }

  // Beams across the hall at head height: below them 1.6-2.1 m of room, above the drone.
  ScenePart beams{"beams.obj", "rich", draw.colour(0.3, 0.5), {}};
  for (int i = 0, n = draw.integer(1, 3); i < n; ++i) {
    const double bottom = round2(draw.uniform(1.6, std::min(2.1, ceiling - 0.6)));
    const double top = round2(std::min(bottom + 0.3, ceiling));
    if (draw.chance(0.5)) {
      const double y = round2(draw.uniform(1.0, W - 1.0));
      beams.mesh.box(Vec3(0, y - 0.1, bottom), Vec3(L, y + 0.1, top));
      comment << describe("beam:", Vec3(0, y - 0.1, bottom), Vec3(L, y + 0.1, top)) << '\n';
    } else {
      const double x = round2(draw.uniform(1.0, L - 1.0));
      beams.mesh.box(Vec3(x - 0.1, 0, bottom), Vec3(x + 0.1, W, top));
      comment << describe("beam:", Vec3(x - 0.1, 0, bottom), Vec3(x + 0.1, W, top)) << '\n';
    }
  }

  s.starts = placeStarts(draw, plan, 1.0, 0.8);
  s.comment = comment.str();
  s.parts.push_back(std::move(floor));
  s.parts.push_back(std::move(shell));
  s.parts.push_back(std::move(walls));
  if (shelves.mesh.triangleCount() > 0) {
    s.parts.push_back(std::move(shelves));
    if (goods.mesh.triangleCount() > 0) s.parts.push_back(std::move(goods));
  }
  if (obstacles.mesh.triangleCount() > 0) s.parts.push_back(std::move(obstacles));
  s.parts.push_back(std::move(beams));
  return out;
}

RandomScene outdoor(std::uint64_t seed) {
  Draw draw(deriveSeed(seed, "random-scene-outdoor"));
  RandomScene out;
  const double L = round2(draw.uniform(14.0, 20.0)), W = round2(draw.uniform(14.0, 20.0));
  const double top = round2(draw.uniform(3.0, 4.0));
  SceneFiles& s = out.files;
  s.box_min = Vec3::Zero();
  s.box_max = Vec3(L, W, top);
  FloorPlan plan({0.0, 0.0, L, W});

  // The ground in 1 m cells: those inside the weak patches have almost no texture.
  std::vector<Rect> weak;
  for (int i = 0, n = draw.integer(1, 3); i < n; ++i) {
    const double sx = round2(draw.uniform(3.0, 7.0)), sy = round2(draw.uniform(3.0, 7.0));
    const double x = round2(draw.uniform(0.0, L - sx)), y = round2(draw.uniform(0.0, W - sy));
    weak.push_back({x, y, x + sx, y + sy});
  }
  ScenePart ground{"ground.obj", "rich", draw.colour(0.4, 0.55), {}};
  ScenePart plain{"plain_ground.obj", "weak", draw.colour(0.55, 0.65), {}};
  const int nx = static_cast<int>(std::ceil(L + 1.0)), ny = static_cast<int>(std::ceil(W + 1.0));
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const double x0 = -0.5 + i, y0 = -0.5 + j, x1 = std::min(x0 + 1.0, L + 0.5), y1 = std::min(y0 + 1.0, W + 0.5);
      const Rect cell{x0 + 0.5 * (x1 - x0) - 1e-3, y0 + 0.5 * (y1 - y0) - 1e-3, x0 + 0.5 * (x1 - x0) + 1e-3, y0 + 0.5 * (y1 - y0) + 1e-3};
      const bool is_weak = std::any_of(weak.begin(), weak.end(), [&](const Rect& w) { return cell.overlaps(w); });
      (is_weak ? plain : ground).mesh.groundQuad(x0, y0, x1, y1);
    }
  }

  ScenePart walls{"walls.obj", "rich", draw.colour(0.5, 0.7), {}};
  addPerimeter(walls.mesh, 0, 0, L, W, round2(draw.uniform(1.0, 2.5)), 0.2);
  // Low walls with gates: one across the yard, sometimes leaving a wide way round at one end,
  // and sometimes a second across the other axis on one side.
  auto gate = [&](double wall_height) {
    Passage p;
    p.width_m = round2(draw.uniform(1.0, 1.2));
    p.height_m = wall_height;
    return p;
  };
  const bool first_along_x = draw.chance(0.5);
  const double span1 = first_along_x ? L : W, across1 = first_along_x ? W : L;
  const double at1 = round2(draw.uniform(0.35 * across1, 0.65 * across1));
  const double to1 = draw.chance(0.5) ? span1 : round2(draw.uniform(0.6, 0.8) * span1);
  const std::vector<double> gates_1 = openingCentres(draw, draw.integer(1, 2), 0.0, to1, 1.2, 0.8, 2.5);
  {
    const double h = round2(draw.uniform(1.0, 2.4));
    std::vector<std::pair<double, Passage>> openings;
    for (double c : gates_1) openings.push_back({c, gate(h)});
    addWall(walls.mesh, plan, {first_along_x, at1, 0.0, to1, 0.25, h, 0.0}, openings, out.passages, 1.6);
  }
  const bool second_wall = draw.chance(0.5);
  const double h2 = round2(draw.uniform(1.0, 2.4));
  const bool low_side = draw.chance(0.5);
  if (const auto at = junctionAwayFrom(draw, 0.35 * span1, 0.65 * span1, gates_1, 2.2); second_wall && at) {
    const double h = h2;
    const double from = low_side ? 0.0 : at1 + 0.125, to = low_side ? at1 - 0.125 : across1;
    const double at2 = *at;
    std::vector<std::pair<double, Passage>> openings;
    for (double c : openingCentres(draw, 1, from, to, 1.2, 0.8, 2.5)) openings.push_back({c, gate(h)});
    addWall(walls.mesh, plan, {!first_along_x, at2, from, to, 0.25, h, 0.0}, openings, out.passages, 1.6);
  }
  std::ostringstream comment;
  comment << "Random outdoor yard (seed " << seed << "), " << L << " x " << W << " m, open sky, box " << top << " m high.\n"
          << describePassages(out.passages, "gate");
  for (const Rect& w : weak) comment << describe("weakly textured ground:", Vec3(w.x0, w.y0, 0), Vec3(w.x1, w.y1, 0)) << '\n';

  ScenePart vehicles{"vehicles.obj", "rich", draw.colour(0.2, 0.7), {}};
  for (int i = 0, n = draw.integer(1, 3); i < n; ++i) {
    const bool car = draw.chance(0.6);
    const double length = round2(car ? draw.uniform(4.0, 4.8) : draw.uniform(5.0, 7.0));
    const double width = round2(car ? draw.uniform(1.7, 1.9) : draw.uniform(2.1, 2.5));
    const bool along_x = draw.chance(0.5);
    const auto r = plan.place(draw, along_x ? length : width, along_x ? width : length, kMinGapM);
    if (!r) continue;
    const Vec3 lo(r->x0, r->y0, 0.0), hi(r->x1, r->y1, 0.0);
    if (car) {
      // Body on wheels, a cabin over its middle.
      const double wheel = 0.3;
      vehicles.mesh.box(Vec3(lo.x(), lo.y(), 0.25), Vec3(hi.x(), hi.y(), 0.95));
      const Vec3 mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
      const Vec3 cabin = along_x ? Vec3(0.28 * half.x() * 2, half.y() - 0.05, 0) : Vec3(half.x() - 0.05, 0.28 * half.y() * 2, 0);
      vehicles.mesh.box(Vec3(mid.x() - cabin.x(), mid.y() - cabin.y(), 0.95), Vec3(mid.x() + cabin.x(), mid.y() + cabin.y(), 1.5));
      for (const double a : {-0.65, 0.65}) {
        const Vec3 c = along_x ? Vec3(mid.x() + a * half.x(), mid.y(), wheel) : Vec3(mid.x(), mid.y() + a * half.y(), wheel);
        const Vec3 axle = along_x ? Vec3(0, half.y(), 0) : Vec3(half.x(), 0, 0);
        vehicles.mesh.cylinder(c - axle, c + axle, wheel, 16);
      }
      comment << describe("car:", lo, Vec3(hi.x(), hi.y(), 1.5)) << '\n';
    } else {
      const double h = round2(draw.uniform(2.2, 3.0));
      vehicles.mesh.box(Vec3(lo.x(), lo.y(), 0.0), Vec3(hi.x(), hi.y(), h));
      comment << describe("van:", lo, Vec3(hi.x(), hi.y(), h)) << '\n';
    }
  }

  ScenePart pipes{"pipes.obj", "rich", draw.colour(0.5, 0.7), {}};
  for (int i = 0, n = draw.integer(1, 2); i < n; ++i) {
    const double radius = round2(draw.uniform(0.1, 0.3)), length = round2(draw.uniform(3.0, 6.0));
    const double height = round2(draw.uniform(0.6, 2.2));
    const bool along_x = draw.chance(0.5);
    const auto r = plan.place(draw, along_x ? length : 2 * radius, along_x ? 2 * radius : length, kMinGapM);
    if (!r) continue;
    const Vec3 mid(0.5 * (r->x0 + r->x1), 0.5 * (r->y0 + r->y1), height);
    const Vec3 half = along_x ? Vec3(0.5 * length, 0, 0) : Vec3(0, 0.5 * length, 0);
    pipes.mesh.cylinder(mid - half, mid + half, radius, 24);
    for (const double a : {-0.7, 0.7}) {  // two supports
      const Vec3 c = mid + a * half;
      pipes.mesh.box(Vec3(c.x() - 0.08, c.y() - 0.08, 0.0), Vec3(c.x() + 0.08, c.y() + 0.08, height - radius));
    }
    comment << describe("pipe:", Vec3(r->x0, r->y0, height - radius), Vec3(r->x1, r->y1, height + radius)) << '\n';
  }

  ScenePart pillars{"pillars.ply", "rich", draw.colour(0.55, 0.75), {}};
  for (int i = 0, n = draw.integer(4, 10); i < n; ++i) {
    const double radius = round2(draw.uniform(0.15, 0.4)), height = round2(draw.uniform(2.0, top + 1.0));
    if (const auto r = plan.place(draw, 2 * radius, 2 * radius, kMinGapM)) {
      pillars.mesh.cylinder(Vec3(r->x0 + radius, r->y0 + radius, 0), Vec3(r->x0 + radius, r->y0 + radius, height), radius, 24);
    }
  }
  ScenePart crates{"crates.obj", "rich", draw.colour(0.45, 0.7), {}};
  for (int i = 0, n = draw.integer(3, 8); i < n; ++i) {
    const double sx = round2(draw.uniform(0.5, 1.4)), sy = round2(draw.uniform(0.5, 1.4));
    const double h = round2(i == 0 ? draw.uniform(0.3, 0.5) : draw.uniform(0.3, 1.5));
    if (const auto r = plan.place(draw, sx, sy, kMinGapM)) crates.mesh.box(Vec3(r->x0, r->y0, 0), Vec3(r->x1, r->y1, h));
  }

  s.starts = placeStarts(draw, plan, 1.0, 0.8);
  s.comment = comment.str();
  s.parts.push_back(std::move(ground));
  if (plain.mesh.triangleCount() > 0) s.parts.push_back(std::move(plain));
  s.parts.push_back(std::move(walls));
  for (ScenePart* p : {&vehicles, &pipes, &pillars, &crates})
    if (p->mesh.triangleCount() > 0) s.parts.push_back(std::move(*p));
  return out;
}

}  // namespace

RandomScene makeRandomScene(RandomSceneKind kind, std::uint64_t seed) {
  RandomScene scene = kind == RandomSceneKind::kIndoor ? indoor(seed) : outdoor(seed);
  scene.name = std::string(enumName<RandomSceneKind>(kind, kRandomSceneKindNames)) + "-" + std::to_string(seed);
  return scene;
}

std::filesystem::path writeRandomScene(RandomSceneKind kind, std::uint64_t seed, const std::filesystem::path& dir) {
  const RandomScene scene = makeRandomScene(kind, seed);
  const std::filesystem::path folder = dir / scene.name;
  writeSceneFiles(scene.files, folder);
  return folder;
}

}  // namespace parallax::sim
