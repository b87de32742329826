// Synthetic labelled fragments (issue 3): the ground truth of the benchmark.
//
// The pipeline of make_fragment():
//  1. The object is an implicit solid, a max/min of named signed distances
//     (the pot's cavity is the one min: its inner corner is concave and stays
//     sharp; every max is a convex crease and is rounded by abrasion, with
//     the circular smooth max of hg_sdf's fOpIntersectionRound).
//  2. Sites are drawn uniformly in the solid; the fragment is the cell of the
//     first. Its boundary towards site j is the bisector plane displaced by
//     fBm value noise of its own seed. A draw is kept when a coarse survey
//     finds at least one original surface, two to five break surfaces and
//     over a third of the mean cell volume; else sites are drawn again.
//  3. The object is turned by a random rotation relative to the sampling
//     grid, so that no face lies along the grid and triangulations differ.
//  4. iso_surface() meshes the zero set; the voxel size is fitted by a
//     half-size pass, a full-size one and, when that misses the target by
//     over 10%, one more. The largest connected component is kept and
//     vertices are projected onto the zero set by a few Newton steps (which
//     pulls them onto sharp creases), except where that would fold a
//     triangle.
//  5. Optionally the triangulation is made irregular (tangential jitter,
//     1→3 splits), then every vertex takes the label of the active term;
//     label regions under min_facet_vertices (counted at the reference
//     resolution) join their main neighbour, and
//     each connected region of a term is one facet.
//  6. Scanner noise moves vertices along their normals; labels and triangles
//     are those of the clean mesh.
// Every random number comes from std::mt19937_64 streams derived from the
// seed, turned into doubles by bit arithmetic (not by <random>'s
// distributions, whose output differs between standard libraries).
#include "sherd/synth.h"

#include "sherd/errors.h"

#include <Eigen/Geometry>
#include <fmt/core.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

namespace sherd {

namespace {

using Vec3d = Eigen::Vector3d;
using Mat3d = Eigen::Matrix3d;

// ---------------------------------------------------------------- random ---

/// SplitMix64's finaliser: a bijective 64-bit mix.
std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Independent random streams of one seed, one per purpose, so that turning
/// on noise does not change the geometry.
enum class Stream : std::uint64_t { geometry = 1, irregular = 2, noise = 3, fracture = 4 };

std::mt19937_64 make_stream(std::uint64_t seed, Stream stream) {
  return std::mt19937_64(mix64(seed ^ mix64(static_cast<std::uint64_t>(stream))));
}

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }

/// Standard normal by Box–Muller.
double gaussian(std::mt19937_64& rng) {
  const double u = 1.0 - uniform01(rng);  // (0, 1]
  const double v = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
}

Vec3d unit_vector(std::mt19937_64& rng) {
  while (true) {
    const Vec3d v(gaussian(rng), gaussian(rng), gaussian(rng));
    if (v.squaredNorm() > 1e-12) return v.normalized();
  }
}

/// A uniformly random rotation (normalised Gaussian quaternion).
Mat3d random_rotation(std::mt19937_64& rng) {
  Eigen::Quaterniond q(gaussian(rng), gaussian(rng), gaussian(rng), gaussian(rng));
  q.normalize();
  return q.toRotationMatrix();
}

// ----------------------------------------------------------------- noise ---

/// Value noise on the integer lattice, fractal sum of octaves, in [-1, 1].
/// Each octave has twice the frequency of the previous and 2^−H times its
/// amplitude, H = 0.5 being the Hurst exponent: rougher at the mesh scale
/// than Brownian H = 1 (gain 0.5), as small-scale fracture relief is.
class FractalNoise {
 public:
  FractalNoise(std::uint64_t seed, double wavelength, int octaves)
      : seed_(seed), frequency_(1.0 / wavelength) {
    std::mt19937_64 rng(seed);
    double amplitude = 1;
    for (int k = 0; k < octaves; ++k) {
      octaves_.push_back({Vec3d(uniform01(rng), uniform01(rng), uniform01(rng)) * 1000.0, amplitude});
      norm_ += amplitude;
      amplitude *= std::numbers::sqrt2 / 2;
    }
  }

  double operator()(const Vec3d& p) const {
    double sum = 0;
    double frequency = frequency_;
    for (std::size_t k = 0; k < octaves_.size(); ++k) {
      sum += octaves_[k].amplitude * value_noise(p * frequency + octaves_[k].offset, seed_ + k);
      frequency *= 2;
    }
    return sum / norm_;
  }

 private:
  static double lattice(std::int64_t x, std::int64_t y, std::int64_t z, std::uint64_t seed) {
    std::uint64_t h = mix64(seed ^ static_cast<std::uint64_t>(x));
    h = mix64(h ^ static_cast<std::uint64_t>(y));
    h = mix64(h ^ static_cast<std::uint64_t>(z));
    return static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0;
  }

  static double fade(double t) { return t * t * t * (t * (6 * t - 15) + 10); }

  static double value_noise(const Vec3d& p, std::uint64_t seed) {
    const Vec3d f(std::floor(p.x()), std::floor(p.y()), std::floor(p.z()));
    const Vec3d t = p - f;
    const auto x = static_cast<std::int64_t>(f.x());
    const auto y = static_cast<std::int64_t>(f.y());
    const auto z = static_cast<std::int64_t>(f.z());
    const double sx = fade(t.x()), sy = fade(t.y()), sz = fade(t.z());
    const auto lerp = [](double a, double b, double s) { return a + s * (b - a); };
    const auto row = [&](std::int64_t dy, std::int64_t dz) {
      return lerp(lattice(x, y + dy, z + dz, seed), lattice(x + 1, y + dy, z + dz, seed), sx);
    };
    return lerp(lerp(row(0, 0), row(1, 0), sy), lerp(row(0, 1), row(1, 1), sy), sz);
  }

  struct Octave {
    Vec3d offset;
    double amplitude;
  };
  std::uint64_t seed_;
  double frequency_;
  double norm_ = 0;
  std::vector<Octave> octaves_;
};

// ---------------------------------------------------------------- solids ---

/// A signed distance and the term (named surface) that gives it.
struct Labelled {
  double d;
  int term;
};

/// Intersection with its convex crease rounded to radius r (sharp for r ≤ 0).
Labelled round_max(Labelled a, Labelled b, double r) {
  const int term = a.d >= b.d ? a.term : b.term;
  if (r <= 0) return {std::max(a.d, b.d), term};
  const double u = std::max(a.d + r, 0.0);
  const double v = std::max(b.d + r, 0.0);
  return {std::min(-r, std::max(a.d, b.d)) + std::sqrt(u * u + v * v), term};
}

Labelled sharp_min(Labelled a, Labelled b) { return a.d <= b.d ? a : b; }

/// Polynomial smooth minimum of width k (smooth union).
double smooth_min(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - 0.25 * h * h * k;
}

/// A Gaussian bump (height > 0) or dent of the slab's top face.
struct Bump {
  double x, y, sigma, height;
};

struct Sphere {
  Vec3d centre;
  double radius;
};

/// One of the objects: its terms, its bounding box and its signed distance.
class Solid {
 public:
  Solid(SynthObject object, std::mt19937_64& rng) : object_(object) {
    switch (object) {
      case SynthObject::brick:
        names_ = {"box +x", "box -x", "box +y", "box -y", "box +z", "box -z"};
        hi_ = Vec3d(0.5, 0.3125, 0.1875);
        lo_ = -hi_;
        break;
      case SynthObject::pot:
        names_ = {"cylinder outer wall", "base underside", "rim", "cylinder inner wall", "base floor"};
        hi_ = Vec3d(kPotRadius, kPotRadius, 0.5);
        lo_ = -hi_;
        break;
      case SynthObject::bowl:
        names_ = {"sphere outer", "sphere inner", "rim"};
        hi_ = Vec3d(kBowlRadius, kBowlRadius, kBowlRim);
        lo_ = Vec3d(-kBowlRadius, -kBowlRadius, -kBowlRadius);
        break;
      case SynthObject::slab: {
        names_ = {"slab +x", "slab -x", "slab +y", "slab -y", "slab top (relief)", "slab bottom"};
        hi_ = kSlabHalf;
        lo_ = -hi_;
        // Twelve alternating bumps and dents 5–15% of the thickness high and
        // σ = 0.05–0.1 wide: visible, with slopes under 0.3.
        double relief = 0;
        for (int i = 0; i < 12; ++i) {
          const double height = kSlabHalf.z() * 2 * uniform(rng, 0.05, 0.15) * (i % 2 ? -1 : 1);
          bumps_.push_back(
              {uniform(rng, -0.5, 0.5), uniform(rng, -0.4, 0.4), uniform(rng, 0.05, 0.1), height});
          relief += std::max(height, 0.0);
        }
        hi_.z() += relief;
        break;
      }
      case SynthObject::organic: {
        names_ = {"organic surface"};
        Vec3d c = Vec3d::Zero();
        for (int i = 0; i < 5; ++i) {
          spheres_.push_back({c, uniform(rng, kMinSphereRadius, 0.3)});
          c += 0.22 * unit_vector(rng);
        }
        Vec3d mean = Vec3d::Zero();
        for (const Sphere& s : spheres_) mean += s.centre / static_cast<double>(spheres_.size());
        lo_ = Vec3d::Constant(1e9);
        hi_ = Vec3d::Constant(-1e9);
        for (Sphere& s : spheres_) {
          s.centre -= mean;
          lo_ = lo_.cwiseMin(s.centre - Vec3d::Constant(s.radius + kBlend));
          hi_ = hi_.cwiseMax(s.centre + Vec3d::Constant(s.radius + kBlend));
        }
        break;
      }
    }
  }

  /// Signed distance at q (object units) with convex creases rounded to r.
  Labelled operator()(const Vec3d& q, double r) const {
    switch (object_) {
      case SynthObject::brick:
        return box(q, hi_, q.z() - hi_.z(), r);
      case SynthObject::pot: {
        const double rho = std::hypot(q.x(), q.y());
        Labelled f = round_max({rho - kPotRadius, 0}, {-0.5 - q.z(), 1}, r);
        f = round_max(f, {q.z() - 0.5, 2}, r);
        const Labelled cavity = sharp_min({kPotRadius - kPotWall - rho, 3}, {q.z() - (kPotBase - 0.5), 4});
        return round_max(f, cavity, r);
      }
      case SynthObject::bowl: {
        const double rho = q.norm();
        const Labelled f = round_max({rho - kBowlRadius, 0}, {kBowlRadius - kBowlWall - rho, 1}, r);
        return round_max(f, {q.z() - kBowlRim, 2}, r);
      }
      case SynthObject::slab: {
        double relief = 0;
        for (const Bump& b : bumps_) {
          const double dx = q.x() - b.x, dy = q.y() - b.y;
          relief += b.height * std::exp(-(dx * dx + dy * dy) / (2 * b.sigma * b.sigma));
        }
        return box(q, kSlabHalf, q.z() - kSlabHalf.z() - relief, r);
      }
      case SynthObject::organic: {
        double d = 1e9;
        for (const Sphere& s : spheres_) d = smooth_min(d, (q - s.centre).norm() - s.radius, kBlend);
        return {d, 0};
      }
    }
    return {1e9, 0};
  }

  [[nodiscard]] const std::vector<std::string>& names() const { return names_; }
  /// Thickness of the thinnest wall: abrasion beyond half of it would
  /// thin the wall instead of rounding its rim.
  [[nodiscard]] double thinnest_wall() const {
    switch (object_) {
      case SynthObject::brick:
        return 2 * hi_.z();
      case SynthObject::pot:
        return kPotWall;
      case SynthObject::bowl:
        return kBowlWall;
      case SynthObject::slab:
        return 2 * kSlabHalf.z();
      case SynthObject::organic:
        return 2 * kMinSphereRadius;
    }
    return 0;
  }
  [[nodiscard]] const Vec3d& lo() const { return lo_; }
  [[nodiscard]] const Vec3d& hi() const { return hi_; }

 private:
  static constexpr double kPotRadius = 0.4, kPotWall = 0.045, kPotBase = 0.06;
  static constexpr double kBowlRadius = 0.5, kBowlWall = 0.04, kBowlRim = -0.1;
  static constexpr double kBlend = 0.15, kMinSphereRadius = 0.18;
  static inline const Vec3d kSlabHalf{0.5, 0.4, 0.05};

  /// Box of half extents e whose +z face is given by `top` (the slab's relief).
  static Labelled box(const Vec3d& q, const Vec3d& e, double top, double r) {
    Labelled f = round_max({q.x() - e.x(), 0}, {-q.x() - e.x(), 1}, r);
    f = round_max(f, {q.y() - e.y(), 2}, r);
    f = round_max(f, {-q.y() - e.y(), 3}, r);
    f = round_max(f, {top, 4}, r);
    return round_max(f, {-q.z() - e.z(), 5}, r);
  }

  SynthObject object_;
  std::vector<std::string> names_;
  Vec3d lo_, hi_;
  std::vector<Bump> bumps_;
  std::vector<Sphere> spheres_;
};

// -------------------------------------------------------------- fragment ---

/// A break surface: the bisector between the fragment's site and site j,
/// displaced by fractal noise.
struct Cut {
  Vec3d point;
  Vec3d normal;
  FractalNoise noise;
};

/// Bound on |∇| of every term without its noise: planes, spheres and
/// cylinders have 1, the slab's relief slopes add under 30%, and the rounded
/// max of two near-parallel terms reaches √2.
constexpr double kLipschitz = 1.5;

/// The object cut by the rough Voronoi cell of sites[0]. Terms are the
/// solid's, then one per other site.
class Fragment {
 public:
  Fragment(const Solid& solid, const std::vector<Vec3d>& sites, const SynthParams& params,
           std::uint64_t fracture_seed)
      : solid_(solid), amplitude_(params.fracture_roughness) {
    const Vec3d& s0 = sites[0];
    const auto original_count = static_cast<int>(solid.names().size());
    for (std::size_t j = 1; j < sites.size(); ++j) {
      cuts_.push_back(
          {0.5 * (s0 + sites[j]), (sites[j] - s0).normalized(),
           FractalNoise(mix64(fracture_seed ^ j), params.fracture_wavelength, params.fracture_octaves)});
      terms_.push_back(original_count + static_cast<int>(j) - 1);
    }
  }

  Labelled operator()(const Vec3d& q, double r) const {
    Labelled f = solid_(q, r);
    for (std::size_t j = 0; j < cuts_.size(); ++j) {
      const Cut& cut = cuts_[j];
      const double plane = (q - cut.point).dot(cut.normal);
      // |noise| ≤ 1: a cut that cannot reach the max leaves it unchanged.
      const double reach = plane + amplitude_;
      if (reach <= f.d && (r <= 0 || reach <= -r)) continue;
      f = round_max(f, {plane + amplitude_ * cut.noise(q), terms_[j]}, r);
    }
    return f;
  }

  [[nodiscard]] int original_terms() const { return static_cast<int>(solid_.names().size()); }
  [[nodiscard]] int term_count() const { return original_terms() + static_cast<int>(cuts_.size()); }
  /// |f(x) − f(y)| ≤ kLipschitz·|x − y| + slack(): the noise moves a cut by
  /// at most its amplitude.
  [[nodiscard]] double slack() const { return 2 * amplitude_; }

 private:
  const Solid& solid_;
  double amplitude_;
  std::vector<Cut> cuts_;
  std::vector<int> terms_;
};

/// What a coarse sampling says about a fragment, in the grid frame.
struct Survey {
  std::size_t object_inside = 0;          ///< samples inside the object
  std::size_t fragment_inside = 0;        ///< samples inside the fragment
  std::vector<std::size_t> near_by_term;  ///< samples within one step of the surface, per term
  Vec3d lo = Vec3d::Constant(1e9), hi = Vec3d::Constant(-1e9);  ///< box of the inside samples
  double step = 0;
};

/// Step of the survey, object units: the thinnest wall (0.04) spans about
/// two samples.
constexpr double kSurveyStep = 1.0 / 48;

/// Bounding box of the rotated object in the grid frame.
std::pair<Vec3d, Vec3d> rotated_box(const Solid& solid, const Mat3d& rotation) {
  Vec3d lo = Vec3d::Constant(1e9), hi = Vec3d::Constant(-1e9);
  for (int c = 0; c < 8; ++c) {
    const Vec3d corner((c & 1 ? solid.hi() : solid.lo()).x(), (c & 2 ? solid.hi() : solid.lo()).y(),
                       (c & 4 ? solid.hi() : solid.lo()).z());
    const Vec3d g = rotation.transpose() * corner;
    lo = lo.cwiseMin(g);
    hi = hi.cwiseMax(g);
  }
  return {lo, hi};
}

Survey survey(const Solid& solid, const Fragment& fragment, const Mat3d& rotation) {
  const auto [lo, hi] = rotated_box(solid, rotation);
  Survey s;
  s.step = kSurveyStep;
  const Vec3d origin = lo - Vec3d::Constant(s.step);
  std::array<int, 3> dims{};
  for (int a = 0; a < 3; ++a) dims[a] = static_cast<int>(std::ceil((hi[a] - lo[a]) / s.step)) + 3;
  const std::size_t count = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  struct Sample {
    Labelled fragment;
    bool in_object;
  };
  std::vector<Sample> samples(count);
  const auto position = [&](std::size_t n) {
    const auto i = static_cast<double>(n % dims[0]);
    const auto j = static_cast<double>(n / dims[0] % dims[1]);
    const auto k = static_cast<double>(n / dims[0] / dims[1]);
    return Vec3d(origin + s.step * Vec3d(i, j, k));
  };
  tbb::parallel_for(std::size_t{0}, count, [&](std::size_t n) {
    const Vec3d q = rotation * position(n);
    samples[n] = {fragment(q, 0), solid(q, 0).d < 0};
  });
  s.near_by_term.assign(fragment.term_count(), 0);
  for (std::size_t n = 0; n < count; ++n) {
    s.object_inside += samples[n].in_object;
    const Labelled& f = samples[n].fragment;
    if (std::abs(f.d) < s.step) ++s.near_by_term[f.term];
    if (f.d < 0) {
      ++s.fragment_inside;
      s.lo = s.lo.cwiseMin(position(n));
      s.hi = s.hi.cwiseMax(position(n));
    }
  }
  return s;
}

/// Original and fracture terms a survey sees on the surface.
std::pair<int, int> surveyed_terms(const Survey& s, int original_terms) {
  constexpr std::size_t kSeen = 8;
  int original = 0, fracture = 0;
  for (std::size_t t = 0; t < s.near_by_term.size(); ++t)
    if (s.near_by_term[t] >= kSeen) ++(static_cast<int>(t) < original_terms ? original : fracture);
  return {original, fracture};
}

// ------------------------------------------------------------------ mesh ---

/// Area-weighted unit vertex normals.
std::vector<Vec3d> vertex_normals_of(const Mesh& mesh) {
  std::vector<Vec3d> normals(mesh.vertex_count(), Vec3d::Zero());
  for (const Triangle& t : mesh.triangles) {
    const Vec3d a = mesh.positions[t[0]].cast<double>();
    const Vec3d n = (mesh.positions[t[1]].cast<double>() - a).cross(mesh.positions[t[2]].cast<double>() - a);
    for (std::uint32_t c : t) normals[c] += n;
  }
  for (Vec3d& n : normals)
    if (n.squaredNorm() > 0) n.normalize();
  return normals;
}

/// Normal of a triangle times twice its area.
Vec3d triangle_normal(const Mesh& mesh, const Triangle& t) {
  const Vec3d a = mesh.positions[t[0]].cast<double>();
  return (mesh.positions[t[1]].cast<double>() - a).cross(mesh.positions[t[2]].cast<double>() - a);
}

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

/// The connected component with the most vertices (ties: the one holding the
/// lowest vertex), unreferenced vertices dropped, vertex order kept.
Mesh largest_component(const Mesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  std::vector<std::uint32_t> parent(n);
  for (std::uint32_t v = 0; v < n; ++v) parent[v] = v;
  for (const Triangle& t : mesh.triangles)
    for (int k = 1; k < 3; ++k) {
      const std::uint32_t a = find_root(parent, t[0]), b = find_root(parent, t[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<std::uint8_t> used(n, 0);
  for (const Triangle& t : mesh.triangles)
    for (std::uint32_t c : t) used[c] = 1;
  std::vector<std::size_t> size(n, 0);
  for (std::uint32_t v = 0; v < n; ++v)
    if (used[v]) ++size[find_root(parent, v)];
  const auto best = static_cast<std::uint32_t>(std::max_element(size.begin(), size.end()) - size.begin());
  std::vector<std::uint32_t> index(n, UINT32_MAX);
  Mesh out;
  for (std::uint32_t v = 0; v < n; ++v)
    if (used[v] && find_root(parent, v) == best) {
      index[v] = static_cast<std::uint32_t>(out.positions.size());
      out.positions.push_back(mesh.positions[v]);
    }
  for (const Triangle& t : mesh.triangles)
    if (index[t[0]] != UINT32_MAX) out.triangles.push_back({index[t[0]], index[t[1]], index[t[2]]});
  return out;
}

/// Newton steps onto the zero set, each at most half a voxel long.
Vec3d project(const Fragment& fragment, Vec3d p, double r, double voxel) {
  const double e = 0.05 * voxel;
  for (int iteration = 0; iteration < 3; ++iteration) {
    const double d = fragment(p, r).d;
    Vec3d g;
    for (int a = 0; a < 3; ++a) {
      Vec3d step = Vec3d::Zero();
      step[a] = e;
      g[a] = (fragment(p + step, r).d - fragment(p - step, r).d) / (2 * e);
    }
    const double g2 = g.squaredNorm();
    if (g2 < 1e-12) break;
    Vec3d move = d / g2 * g;
    if (move.norm() > 0.5 * voxel) move *= 0.5 * voxel / move.norm();
    p -= move;
    if (std::abs(d) < 1e-7 * voxel) break;
  }
  return p;
}

/// Projects the given positions (object frame) in parallel.
void project_all(const Fragment& fragment, std::vector<Vec3d>& points, double r, double voxel) {
  tbb::parallel_for(std::size_t{0}, points.size(),
                    [&](std::size_t i) { points[i] = project(fragment, points[i], r, voxel); });
}

/// Moves the vertices to `target`, except those whose move would turn an
/// incident triangle by more than 30° or shrink it below 30% of its area
/// (Newton steps onto a sharp crease can fold or collapse the bevel
/// triangles): those go back, round after round, until no triangle is.
void move_without_folding(Mesh& mesh, const std::vector<Vec3d>& target) {
  const std::vector<Vec3> before = mesh.positions;
  std::vector<Vec3d> normal_before(mesh.triangle_count());
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    normal_before[t] = triangle_normal(mesh, mesh.triangles[t]);
  for (std::size_t v = 0; v < target.size(); ++v) mesh.positions[v] = target[v].cast<float>();
  std::vector<std::uint8_t> back(mesh.vertex_count());
  while (true) {
    std::fill(back.begin(), back.end(), 0);
    bool any = false;
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      const Vec3d& b = normal_before[t];
      const Vec3d a = triangle_normal(mesh, mesh.triangles[t]);
      if (a.dot(b) >= 0.866 * a.norm() * b.norm() && a.norm() >= 0.3 * b.norm()) continue;
      for (std::uint32_t c : mesh.triangles[t])
        if (mesh.positions[c] != before[c]) back[c] = any = true;
    }
    if (!any) return;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
      if (back[v]) mesh.positions[v] = before[v];
  }
}

constexpr double kJitter = 0.25;     // tangential jitter, in ℓ
constexpr double kSplitShare = 0.3;  // share of triangles split 1→3

/// Jitters vertices tangentially (back onto the surface) where that folds
/// nothing, then splits a share of the triangles 1→3.
void make_irregular(Mesh& mesh, const Fragment& fragment, double r, double voxel, std::mt19937_64& rng) {
  const double ell = mean_edge_length(mesh, vertex_neighbours(mesh));
  const std::vector<Vec3d> normals = vertex_normals_of(mesh);
  std::vector<Vec3d> moved(mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3d& n = normals[v];
    const Vec3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    const double radius = kJitter * ell * std::sqrt(uniform01(rng));
    const double angle = 2 * std::numbers::pi * uniform01(rng);
    moved[v] = mesh.positions[v].cast<double>() + radius * (std::cos(angle) * t1 + std::sin(angle) * t2);
  }
  project_all(fragment, moved, r, voxel);
  move_without_folding(mesh, moved);

  // 1→3 splits at a random interior point, projected unless that folds them.
  struct Split {
    std::uint32_t triangle;
    Vec3d flat;
  };
  std::vector<Split> splits;
  for (std::uint32_t t = 0; t < mesh.triangle_count(); ++t) {
    if (uniform01(rng) >= kSplitShare) continue;
    const std::array<double, 3> w{uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0)};
    const double sum = w[0] + w[1] + w[2];
    Vec3d p = Vec3d::Zero();
    for (int k = 0; k < 3; ++k) p += w[k] / sum * mesh.positions[mesh.triangles[t][k]].cast<double>();
    splits.push_back({t, p});
  }
  std::vector<Vec3d> projected(splits.size());
  for (std::size_t i = 0; i < splits.size(); ++i) projected[i] = splits[i].flat;
  project_all(fragment, projected, r, voxel);
  for (std::size_t i = 0; i < splits.size(); ++i) {
    const Triangle t = mesh.triangles[splits[i].triangle];
    const Vec3d n = triangle_normal(mesh, t);
    const auto p = static_cast<std::uint32_t>(mesh.positions.size());
    mesh.positions.push_back(projected[i].cast<float>());
    const std::array<Triangle, 3> parts{Triangle{t[0], t[1], p}, Triangle{t[1], t[2], p},
                                        Triangle{t[2], t[0], p}};
    bool folds = false;
    for (const Triangle& part : parts) {
      const Vec3d m = triangle_normal(mesh, part);
      if (m.dot(n) < 0.2 * m.norm() * n.norm()) folds = true;
    }
    if (folds) mesh.positions.back() = splits[i].flat.cast<float>();
    mesh.triangles[splits[i].triangle] = parts[0];
    mesh.triangles.push_back(parts[1]);
    mesh.triangles.push_back(parts[2]);
  }
}

// ---------------------------------------------------------------- labels ---

/// Connected regions of equal term over mesh edges, numbered in order of
/// their lowest vertex.
std::vector<std::uint32_t> term_regions(const Csr& neighbours, const std::vector<int>& term,
                                        std::uint32_t& count) {
  const std::size_t n = term.size();
  std::vector<std::uint32_t> region(n, UINT32_MAX);
  std::vector<std::uint32_t> queue;
  count = 0;
  for (std::uint32_t seed = 0; seed < n; ++seed) {
    if (region[seed] != UINT32_MAX) continue;
    region[seed] = count;
    queue.assign(1, seed);
    for (std::size_t head = 0; head < queue.size(); ++head)
      for (std::uint32_t u : neighbours[queue[head]])
        if (region[u] == UINT32_MAX && term[u] == term[seed]) {
          region[u] = count;
          queue.push_back(u);
        }
    ++count;
  }
  return region;
}

/// Gives every region smaller than `min_size` the term it shares most edges
/// with (ties: the lower term), until none is left or nothing changes.
void absorb_small_regions(const Csr& neighbours, std::vector<int>& term, int term_count,
                          std::size_t min_size) {
  std::vector<std::size_t> tally(term_count, 0);
  for (int round = 0; round < 32; ++round) {
    std::uint32_t count = 0;
    const std::vector<std::uint32_t> region = term_regions(neighbours, term, count);
    std::vector<std::vector<std::uint32_t>> members(count);
    for (std::uint32_t v = 0; v < region.size(); ++v) members[region[v]].push_back(v);
    bool changed = false;
    for (const std::vector<std::uint32_t>& m : members) {
      if (m.size() >= min_size) continue;
      const int own = term[m.front()];
      std::fill(tally.begin(), tally.end(), 0);
      for (std::uint32_t v : m)
        for (std::uint32_t u : neighbours[v])
          if (term[u] != own) ++tally[term[u]];
      const auto best = static_cast<int>(std::max_element(tally.begin(), tally.end()) - tally.begin());
      if (tally[best] == 0) continue;
      for (std::uint32_t v : m) term[v] = best;
      changed = true;
    }
    if (!changed) return;
  }
}

/// Labels vertices by their active term and turns connected label regions
/// into facets: original ones first, each kind by term, then by lowest vertex.
void label_facets(const Fragment& fragment, const std::vector<std::string>& names, double r,
                  std::size_t min_size, SynthFragment& out) {
  const Mesh& mesh = out.mesh;
  std::vector<int> term(mesh.vertex_count());
  tbb::parallel_for(std::size_t{0}, mesh.vertex_count(),
                    [&](std::size_t v) { term[v] = fragment(mesh.positions[v].cast<double>(), r).term; });
  const Csr neighbours = vertex_neighbours(mesh);
  absorb_small_regions(neighbours, term, fragment.term_count(), min_size);

  std::uint32_t count = 0;
  const std::vector<std::uint32_t> region = term_regions(neighbours, term, count);
  std::vector<int> region_term(count);
  std::vector<std::size_t> region_size(count, 0);
  for (std::uint32_t v = 0; v < region.size(); ++v) {
    region_term[region[v]] = term[v];
    ++region_size[region[v]];
  }
  const auto is_fracture = [&](int t) { return t >= fragment.original_terms(); };
  std::vector<std::uint32_t> order(count);
  for (std::uint32_t i = 0; i < count; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const int ta = region_term[a], tb = region_term[b];
    if (is_fracture(ta) != is_fracture(tb)) return !is_fracture(ta);
    return ta != tb ? ta < tb : a < b;
  });
  std::vector<int> parts_of_term(fragment.term_count(), 0);
  for (std::uint32_t i = 0; i < count; ++i) ++parts_of_term[region_term[i]];

  std::vector<std::int32_t> facet_of_region(count);
  std::vector<int> part_seen(fragment.term_count(), 0);
  int fractures = 0;
  out.facets.clear();
  for (std::uint32_t i : order) {
    const int t = region_term[i];
    facet_of_region[i] = static_cast<std::int32_t>(out.facets.size());
    SynthFacet facet;
    facet.fracture = is_fracture(t);
    facet.vertex_count = region_size[i];
    if (facet.fracture)
      facet.name = fmt::format("fracture {}", ++fractures);
    else if (parts_of_term[t] > 1)
      facet.name = fmt::format("{} (part {})", names[t], ++part_seen[t]);
    else
      facet.name = names[t];
    out.facets.push_back(std::move(facet));
  }
  out.gt_facet.resize(mesh.vertex_count());
  out.gt_fracture.resize(mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    out.gt_facet[v] = facet_of_region[region[v]];
    out.gt_fracture[v] = out.facets[out.gt_facet[v]].fracture ? 1 : 0;
  }
}

// -------------------------------------------------------------- pipeline ---

void validate(const SynthParams& p) {
  const auto fail = [](const std::string& what) { throw InvalidParams("synth: " + what); };
  if (p.target_vertices < 2000 || p.target_vertices > 20'000'000)
    fail(fmt::format("target vertices {} outside [2000, 20000000]", p.target_vertices));
  if (p.reference_vertices < 100 || p.reference_vertices > 20'000'000)
    fail(fmt::format("reference vertices {} outside [100, 20000000]", p.reference_vertices));
  if (p.sites < 2 || p.sites > 64) fail(fmt::format("sites {} outside [2, 64]", p.sites));
  if (!(p.abrasion_radius >= 0 && p.abrasion_radius <= 20))
    fail(fmt::format("abrasion radius {} outside [0, 20] mean edge lengths", p.abrasion_radius));
  if (!(p.noise_amplitude >= 0 && p.noise_amplitude <= 5))
    fail(fmt::format("noise amplitude {} outside [0, 5] mean edge lengths", p.noise_amplitude));
  if (!(p.fracture_roughness >= 0 && p.fracture_roughness <= 0.1))
    fail(fmt::format("fracture roughness {} outside [0, 0.1]", p.fracture_roughness));
  if (!(p.fracture_wavelength >= 0.01 && p.fracture_wavelength <= 10))
    fail(fmt::format("fracture wavelength {} outside [0.01, 10]", p.fracture_wavelength));
  if (p.fracture_octaves < 1 || p.fracture_octaves > 12)
    fail(fmt::format("fracture octaves {} outside [1, 12]", p.fracture_octaves));
}

std::vector<Vec3d> draw_sites(const Solid& solid, int count, std::mt19937_64& rng) {
  std::vector<Vec3d> sites;
  while (static_cast<int>(sites.size()) < count) {
    const Vec3d q(uniform(rng, solid.lo().x(), solid.hi().x()), uniform(rng, solid.lo().y(), solid.hi().y()),
                  uniform(rng, solid.lo().z(), solid.hi().z()));
    if (solid(q, 0).d < 0) sites.push_back(q);
  }
  return sites;
}

/// A meshed pass at one voxel size, before labels.
struct Pass {
  Mesh mesh;
  double voxel = 0;
  double abrasion = 0;  ///< r, object units
  double ell = 0;       ///< mean edge length
};

Pass mesh_pass(const Fragment& fragment, const Mat3d& rotation, const Survey& s, double voxel, double r,
               const SynthParams& params) {
  SampleGrid grid;
  grid.voxel_size = voxel;
  const double margin = 2 * s.step + voxel;
  grid.origin = s.lo - Vec3d::Constant(margin);
  for (int a = 0; a < 3; ++a)
    grid.dims[a] = static_cast<int>(std::ceil((s.hi[a] - s.lo[a] + 2 * margin) / voxel)) + 1;
  Mesh mesh = iso_surface([&](const Vec3d& g) { return fragment(rotation * g, r).d; }, grid, kLipschitz,
                          fragment.slack());
  mesh = largest_component(mesh);
  std::vector<Vec3d> points(mesh.vertex_count());
  for (std::size_t v = 0; v < points.size(); ++v) {
    points[v] = rotation * mesh.positions[v].cast<double>();
    mesh.positions[v] = points[v].cast<float>();
  }
  project_all(fragment, points, r, voxel);
  move_without_folding(mesh, points);
  if (params.irregular) {
    std::mt19937_64 rng = make_stream(params.seed, Stream::irregular);
    make_irregular(mesh, fragment, r, voxel, rng);
  }
  const double ell = mean_edge_length(mesh, vertex_neighbours(mesh));
  return {std::move(mesh), voxel, r, ell};
}

}  // namespace

std::string_view to_string(SynthObject object) {
  switch (object) {
    case SynthObject::brick:
      return "brick";
    case SynthObject::pot:
      return "pot";
    case SynthObject::bowl:
      return "bowl";
    case SynthObject::slab:
      return "slab";
    case SynthObject::organic:
      return "organic";
  }
  return "?";
}

std::vector<SynthObject> all_synth_objects() {
  return {SynthObject::brick, SynthObject::pot, SynthObject::bowl, SynthObject::slab, SynthObject::organic};
}

std::optional<SynthObject> parse_synth_object(std::string_view name) {
  for (SynthObject o : all_synth_objects())
    if (to_string(o) == name) return o;
  return std::nullopt;
}

SynthFragment make_fragment(const SynthParams& params) {
  validate(params);
  std::mt19937_64 rng = make_stream(params.seed, Stream::geometry);
  const Solid solid(params.object, rng);
  const Mat3d rotation = random_rotation(rng);
  const std::uint64_t fracture_seed = make_stream(params.seed, Stream::fracture)();

  // Draw sites until the first one's cell is a plausible sherd.
  constexpr int kMaxAttempts = 200;
  const int wanted_fractures = std::min(2, params.sites - 1);
  std::vector<Vec3d> sites;
  std::optional<Survey> found;
  int attempts = 0;
  while (!found && attempts < kMaxAttempts) {
    ++attempts;
    sites = draw_sites(solid, params.sites, rng);
    const Fragment candidate(solid, sites, params, fracture_seed);
    Survey s = survey(solid, candidate, rotation);
    const auto [original, fracture] = surveyed_terms(s, candidate.original_terms());
    const bool big_enough =
        static_cast<double>(s.fragment_inside * params.sites) >= 0.35 * static_cast<double>(s.object_inside);
    if (original >= 1 && fracture >= wanted_fractures && fracture <= 5 && big_enough) found = std::move(s);
  }
  if (!found)
    throw InvalidParams(fmt::format("synth: no usable {} fragment in {} draws of {} sites",
                                    to_string(params.object), kMaxAttempts, params.sites));
  const Fragment fragment(solid, sites, params, fracture_seed);
  std::vector<std::string> names = solid.names();
  names.resize(fragment.term_count());

  // Fit the voxel size: a half-size pass measures how vertices and ℓ scale
  // with it (a dual iso-surface has about one vertex per surface voxel,
  // about 1.5·area/voxel² for random orientations), then full-size passes.
  std::size_t near = 0;
  for (std::size_t c : found->near_by_term) near += c;
  const double area = static_cast<double>(near) * found->step * found->step / 2;
  const double growth = params.irregular ? 1 + 2 * kSplitShare : 1;
  const auto target = static_cast<double>(params.target_vertices);
  double voxel = std::sqrt(1.5 * area * growth / (target / 2));
  double ell_per_voxel = 1.0;
  // ℓ_ref / ℓ: edge length scales as 1/√vertices on the same surface.
  const double reference_scale = std::sqrt(target / static_cast<double>(params.reference_vertices));
  Pass pass;
  for (int k = 0; k < 3; ++k) {
    const double r = std::min(params.abrasion_radius * reference_scale * ell_per_voxel * voxel,
                              solid.thinnest_wall() / 2);
    pass = mesh_pass(fragment, rotation, *found, voxel, r, params);
    if (pass.mesh.vertex_count() == 0)
      throw InvalidParams(
          fmt::format("synth: the {} fragment vanished at voxel size {:.4g}; ask for more vertices",
                      to_string(params.object), voxel));
    const double ratio = static_cast<double>(pass.mesh.vertex_count()) / target;
    if (k > 0 && std::abs(ratio - 1) < 0.1) break;
    ell_per_voxel = pass.ell / pass.voxel;
    voxel *= std::sqrt(ratio);
  }

  SynthFragment out;
  out.mesh = std::move(pass.mesh);
  out.mean_edge_length = pass.ell;
  out.voxel_size = pass.voxel;
  out.abrasion_length = pass.abrasion;
  out.attempts = attempts;
  // The smallest facet is a physical size, like the abrasion and the noise:
  // min_facet_vertices at the reference resolution (and never fewer
  // vertices than that here), so a finer mesh of the same fragment does not
  // gain facets that hold a vertex or two at the reference resolution.
  const double finer =
      static_cast<double>(out.mesh.vertex_count()) / static_cast<double>(params.reference_vertices);
  const auto min_facet =
      std::max(params.min_facet_vertices,
               static_cast<std::size_t>(std::ceil(static_cast<double>(params.min_facet_vertices) * finer)));
  label_facets(fragment, names, pass.abrasion, min_facet, out);

  if (params.noise_amplitude > 0) {
    std::mt19937_64 noise = make_stream(params.seed, Stream::noise);
    const std::vector<Vec3d> normals = vertex_normals_of(out.mesh);
    const double sigma = params.noise_amplitude * reference_scale * pass.ell;
    for (std::size_t v = 0; v < out.mesh.vertex_count(); ++v)
      out.mesh.positions[v] += (sigma * gaussian(noise) * normals[v]).cast<float>();
  }
  return out;
}

}  // namespace sherd
