#include "levyswarm/experiment/experiment_theory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "levyswarm/agents/rng.h"
#include "levyswarm/agents/auto_exponent.h"
#include "levyswarm/agents/step_length.h"

namespace levyswarm::experiment {

namespace {

// A target's disc as registered in one grid cell: the centre in the image of the canonical
// square that lies next to that cell.
struct Entry {
  int32_t id;
  double x;
  double y;
};

// Uniform grid over the periodic square; each disc is registered in every cell its bounding box
// overlaps, so the first entry point of a segment into any disc lies in a cell that lists it.
class Grid {
 public:
  Grid(const std::vector<double>& xs, const std::vector<double>& ys, double side, double r,
       double min_cell)
      : side_(side), r_(r) {
    n_ = std::max(1, static_cast<int>(std::floor(side / min_cell)));
    cell_ = side / n_;
    std::vector<std::vector<Entry>> cells(static_cast<std::size_t>(n_) * n_);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const int x0 = static_cast<int>(std::floor((xs[i] - r) / cell_));
      const int x1 = static_cast<int>(std::floor((xs[i] + r) / cell_));
      const int y0 = static_cast<int>(std::floor((ys[i] - r) / cell_));
      const int y1 = static_cast<int>(std::floor((ys[i] + r) / cell_));
      for (int cx = x0; cx <= x1; ++cx)
        for (int cy = y0; cy <= y1; ++cy) {
          const int wx = floor_div(cx);
          const int wy = floor_div(cy);
          // The image of the target next to the canonical cell (cx - wx n, cy - wy n).
          cells[index(cx - wx * n_, cy - wy * n_)].push_back(
              {static_cast<int32_t>(i), xs[i] - wx * side, ys[i] - wy * side});
        }
    }
    offsets_.assign(cells.size() + 1, 0);
    for (std::size_t c = 0; c < cells.size(); ++c) offsets_[c + 1] = offsets_[c] + cells[c].size();
    entries_.reserve(offsets_.back());
    for (const auto& c : cells) entries_.insert(entries_.end(), c.begin(), c.end());
  }

  double cell() const { return cell_; }
  int n() const { return n_; }
  int floor_div(int c) const { return c >= 0 ? c / n_ : -((-c + n_ - 1) / n_); }
  std::size_t index(int cx, int cy) const {
    return static_cast<std::size_t>(cx) * n_ + static_cast<std::size_t>(cy);
  }
  // Entries of the unwrapped cell (cx, cy), with the shift that maps them next to it.
  template <class Fn>
  void for_each(int cx, int cy, Fn&& fn) const {
    const int wx = floor_div(cx);
    const int wy = floor_div(cy);
    const std::size_t c = index(cx - wx * n_, cy - wy * n_);
    const double sx = wx * side_;
    const double sy = wy * side_;
    for (std::size_t k = offsets_[c]; k < offsets_[c + 1]; ++k)
      fn(entries_[k].id, entries_[k].x + sx, entries_[k].y + sy);
  }

 private:
  double side_;
  double r_;
  int n_ = 1;
  double cell_ = 1;
  std::vector<std::size_t> offsets_;
  std::vector<Entry> entries_;
};

double wrap(double v, double side) {
  double w = std::fmod(v, side);
  if (w < 0) w += side;
  if (w >= side) w = 0;
  return w;
}

// Distance on the torus.
double torus_distance(double ax, double ay, double bx, double by, double side) {
  double dx = std::fabs(ax - bx);
  double dy = std::fabs(ay - by);
  dx = std::min(dx, side - dx);
  dy = std::min(dy, side - dy);
  return std::hypot(dx, dy);
}

}  // namespace

double theory_lambda_m(const TheoryParams& p) { return p.lambda_over_rv * p.sensing_range_m; }

double mean_field_eta(double mu, double lambda_m, double r_v) {
  const double flights = agents::mean_flights(lambda_m / r_v, mu);
  // <l> = integral of l P(l) over [r_v, lambda] + lambda P(l > lambda), P(l) = (mu-1) r_v^(mu-1) l^-mu.
  double mean_l;
  if (std::fabs(mu - 2.0) < 1e-9) {
    mean_l = r_v * std::log(lambda_m / r_v) + r_v;
  } else {
    mean_l = (mu - 1.0) / (2.0 - mu) * (std::pow(lambda_m, 2.0 - mu) - std::pow(r_v, 2.0 - mu)) *
                 std::pow(r_v, mu - 1.0) +
             lambda_m * std::pow(r_v / lambda_m, mu - 1.0);
  }
  return 1.0 / (flights * mean_l);
}

TheoryResult simulate_viswanathan(const TheoryParams& p, uint64_t seed) {
  if (!(p.mu > 1.0 && p.mu <= 10.0)) throw std::invalid_argument("theory: mu must be in (1, 10]");
  if (!(p.lambda_over_rv > 1.0)) throw std::invalid_argument("theory: lambda/r_v must be > 1");
  if (!(p.sensing_range_m > 0)) throw std::invalid_argument("theory: r_v must be > 0");
  if (p.targets_in_box < 1) throw std::invalid_argument("theory: targets_in_box must be >= 1");
  if (p.finds < 1) throw std::invalid_argument("theory: finds must be >= 1");
  const double r = p.sensing_range_m;
  const double lambda = theory_lambda_m(p);
  // lambda = 1 / (2 r_v rho): the density, then the square that holds targets_in_box of them.
  const double density = 1.0 / (2.0 * r * lambda);
  const double side = std::sqrt(p.targets_in_box / density);

  Rng target_rng = Rng::for_stream(seed, "targets");
  std::vector<double> xs(p.targets_in_box);
  std::vector<double> ys(p.targets_in_box);
  for (int i = 0; i < p.targets_in_box; ++i) {
    xs[i] = target_rng.uniform(0.0, side);
    ys[i] = target_rng.uniform(0.0, side);
  }
  // Cells of about one target each, but at least a disc's diameter.
  const Grid grid(xs, ys, side, r, std::max(2.0 * r, std::sqrt(1.0 / density)));

  TheoryResult out;
  out.box_side_m = side;
  Rng rng = Rng::for_stream(seed, "flights");
  double px = rng.uniform(0.0, side);
  double py = rng.uniform(0.0, side);

  // Targets whose disc holds the searcher at a flight's start: not detected until it has left.
  std::vector<int32_t> inside;
  {
    const int cx = static_cast<int>(std::floor(px / grid.cell()));
    const int cy = static_cast<int>(std::floor(py / grid.cell()));
    grid.for_each(cx, cy, [&](int32_t id, double tx, double ty) {
      if (std::hypot(px - tx, py - ty) <= r &&
          std::find(inside.begin(), inside.end(), id) == inside.end())
        inside.push_back(id);
    });
  }

  const double cell = grid.cell();
  const double cap = 1000.0 * side;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  while (out.finds < static_cast<uint64_t>(p.finds)) {
    if (out.flights >= p.max_flights) {
      out.budget_exhausted = true;
      break;
    }
    ++out.flights;
    const double theta = rng.uniform(0.0, 2.0 * std::numbers::pi);
    const double dx = std::cos(theta);
    const double dy = std::sin(theta);
    const double length = agents::sample_power_law(p.mu, r, kInf, rng);

    // Walk the cells along the segment (Amanatides-Woo) until the first disc entry is behind
    // the current cell's exit or the flight ends.
    int cx = static_cast<int>(std::floor(px / cell));
    int cy = static_cast<int>(std::floor(py / cell));
    const int step_x = dx > 0 ? 1 : -1;
    const int step_y = dy > 0 ? 1 : -1;
    const double t_dx = dx != 0 ? std::fabs(cell / dx) : kInf;
    const double t_dy = dy != 0 ? std::fabs(cell / dy) : kInf;
    double t_max_x = dx != 0 ? ((dx > 0 ? (cx + 1) * cell : cx * cell) - px) / dx : kInf;
    double t_max_y = dy != 0 ? ((dy > 0 ? (cy + 1) * cell : cy * cell) - py) / dy : kInf;
    double best_t = kInf;
    int32_t best_id = -1;
    for (;;) {
      grid.for_each(cx, cy, [&](int32_t id, double tx, double ty) {
        const double fx = px - tx;
        const double fy = py - ty;
        const double c = fx * fx + fy * fy - r * r;
        if (c <= 0) return;  // starts inside (only a listed target; rounding at the rim)
        for (int32_t skip : inside)
          if (skip == id) return;  // a target the searcher has not left yet
        const double b = fx * dx + fy * dy;
        if (b >= 0) return;  // moving away
        const double disc = b * b - c;
        if (disc < 0) return;
        const double t = -b - std::sqrt(disc);
        if (t < best_t) {
          best_t = t;
          best_id = id;
        }
      });
      const double t_exit = std::min(t_max_x, t_max_y);
      if (best_t <= t_exit || t_exit >= length || t_exit >= cap) break;
      if (t_max_x < t_max_y) {
        cx += step_x;
        t_max_x += t_dx;
      } else {
        cy += step_y;
        t_max_y += t_dy;
      }
    }
    const bool hit = best_t <= length;
    double travelled = hit ? best_t : length;
    if (!hit && !(travelled < cap)) {
      travelled = cap;  // a flight longer than 1000 box sides: ends there (never seen)
      ++out.capped_flights;
    }
    px = wrap(px + travelled * dx, side);
    py = wrap(py + travelled * dy, side);
    out.distance_m += travelled;
    std::erase_if(inside, [&](int32_t id) {
      return torus_distance(px, py, xs[id], ys[id], side) >= r;
    });
    if (hit) {
      ++out.finds;
      ++out.truncated_flights;
      if (std::find(inside.begin(), inside.end(), best_id) == inside.end())
        inside.push_back(best_id);
    }
  }
  out.eta_per_m = out.distance_m > 0 ? static_cast<double>(out.finds) / out.distance_m : 0.0;
  out.eta_lambda = out.eta_per_m * lambda;
  return out;
}

}  // namespace levyswarm::experiment
