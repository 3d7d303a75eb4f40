// Shape descriptor `d2`: the D2 shape distribution of Osada, Funkhouser, Chazelle and Dobkin
// (2002), the histogram of distances between random pairs of points on the surface.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <sfx/error.hpp>
#include <sfx/plugin.hpp>

namespace {

using namespace sfx;

// A double in [0, 1) from the top 53 bits of one draw. Our own mapping, not
// std::uniform_real_distribution, whose sequence differs between standard libraries.
double uniform01(std::mt19937_64& generator) { return static_cast<double>(generator() >> 11) * 0x1.0p-53; }

// Area-weighted random points on a triangle mesh: a triangle by binary search in the cumulative
// area table, then a point in it by the square-root barycentric formula (uniform in area).
class SurfaceSampler {
 public:
  explicit SurfaceSampler(const TriangleMesh& mesh) : mesh_(mesh) {
    cumulative_.reserve(mesh.triangles.size());
    double total = 0;
    for (const Triangle& t : mesh.triangles) {
      total += triangle_area(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
      cumulative_.push_back(total);
    }
    if (mesh.triangles.empty() || !(total > 0) || !std::isfinite(total))
      throw PluginError("d2: mesh '" + mesh.source + "' has " + std::to_string(mesh.triangles.size()) +
                        " triangles and surface area " + std::to_string(total) +
                        "; a shape distribution needs a surface of positive, finite area");
    // guide_[b]: the first triangle whose cumulative area exceeds b/G of the total (G = guide
    // buckets). A draw in bucket b then searches only between guide_[b] and guide_[b + 1]: on
    // SHREC meshes an unguided binary search took three quarters of the time.
    const std::size_t buckets = cumulative_.size();
    guide_.resize(buckets + 1);
    for (std::size_t b = 0; b <= buckets; ++b)
      guide_[b] = first_above(static_cast<double>(b) / static_cast<double>(buckets) * total, 0, cumulative_.size());
  }

  Vec3 sample(std::mt19937_64& generator) const {
    const double r = uniform01(generator);
    const double u = r * cumulative_.back();
    // The first triangle whose cumulative area exceeds u (zero-area triangles are never chosen),
    // searched in u's guide bucket. Rounding can put u just outside it: the answer is checked
    // and, if wrong, searched in the whole table, so it is always the unguided search's.
    const std::size_t n = cumulative_.size();
    const std::size_t bucket = std::min(n - 1, static_cast<std::size_t>(r * static_cast<double>(n)));
    std::size_t face = first_above(u, guide_[bucket], std::min(n, guide_[bucket + 1] + 1));
    if (!(face < n && cumulative_[face] > u && (face == 0 || cumulative_[face - 1] <= u))) face = first_above(u, 0, n);
    face = std::min(face, n - 1);  // u rounded up to the total
    const Triangle& t = mesh_.triangles[face];
    const double r1 = std::sqrt(uniform01(generator));
    const double r2 = uniform01(generator);
    const Vec3& a = mesh_.vertices[t[0]];
    const Vec3& b = mesh_.vertices[t[1]];
    const Vec3& c = mesh_.vertices[t[2]];
    return a * (1 - r1) + b * (r1 * (1 - r2)) + c * (r1 * r2);
  }

 private:
  // The first index in [first, last) whose cumulative area exceeds u, or last.
  std::size_t first_above(double u, std::size_t first, std::size_t last) const {
    return static_cast<std::size_t>(std::upper_bound(cumulative_.begin() + first, cumulative_.begin() + last, u) -
                                    cumulative_.begin());
  }

  const TriangleMesh& mesh_;
  std::vector<double> cumulative_;
  std::vector<std::size_t> guide_;
};

enum class HistogramDistance { l1, l2, chi2, emd1 };

HistogramDistance parse_distance(const std::string& name) {
  if (name == "l1") return HistogramDistance::l1;
  if (name == "l2") return HistogramDistance::l2;
  if (name == "chi2") return HistogramDistance::chi2;
  if (name == "emd1") return HistogramDistance::emd1;
  throw PluginError("d2: unknown distance '" + name + "'; use l1, l2, chi2 or emd1");
}

class D2 final : public ShapeDescriptor {
 public:
  explicit D2(const Params& p)
      : pairs_(static_cast<std::size_t>(p.get_int("pairs"))),
        bins_(static_cast<std::size_t>(p.get_int("bins"))),
        range_(p.get_real("range")),
        seed_(static_cast<std::uint64_t>(p.get_int("seed"))),
        distance_(parse_distance(p.get_string("distance"))) {}

  std::vector<double> evaluate(const TriangleMesh& mesh, const MeshContext&) const override {
    const SurfaceSampler sampler(mesh);
    // One sequential stream per mesh: the result does not depend on threads or call order.
    std::mt19937_64 generator(seed_);
    std::vector<double> lengths(pairs_);
    double sum = 0;
    for (double& d : lengths) {
      const Vec3 p = sampler.sample(generator);
      const Vec3 q = sampler.sample(generator);
      d = norm(p - q);
      sum += d;
    }
    const double mean = sum / static_cast<double>(pairs_);
    if (!(mean > 0) || !std::isfinite(mean))
      throw PluginError("d2: mesh '" + mesh.source + "': the mean distance between sampled points is " +
                        std::to_string(mean) + "; the surface must not collapse to a point");
    // Distances over their mean (scale invariance); those beyond `range` count in the last bin.
    const double to_bin = static_cast<double>(bins_) / (range_ * mean);
    std::vector<std::uint64_t> counts(bins_, 0);
    for (const double d : lengths) {
      const double x = d * to_bin;
      const std::size_t bin = x < static_cast<double>(bins_) ? static_cast<std::size_t>(x) : bins_ - 1;
      ++counts[bin];
    }
    std::vector<double> histogram(bins_);
    for (std::size_t i = 0; i < bins_; ++i) histogram[i] = static_cast<double>(counts[i]) / static_cast<double>(pairs_);
    return histogram;
  }

  double distance(const std::vector<double>& a, const std::vector<double>& b) const override {
    if (a.size() != bins_ || b.size() != bins_)
      throw PluginError("d2: cannot compare histograms of " + std::to_string(a.size()) + " and " +
                        std::to_string(b.size()) + " bins with a d2 of bins = " + std::to_string(bins_) +
                        "; both must come from this d2's evaluate()");
    double sum = 0;
    switch (distance_) {
      case HistogramDistance::l1:
        for (std::size_t i = 0; i < bins_; ++i) sum += std::abs(a[i] - b[i]);
        return sum;
      case HistogramDistance::l2:
        for (std::size_t i = 0; i < bins_; ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
        return std::sqrt(sum);
      case HistogramDistance::chi2:
        for (std::size_t i = 0; i < bins_; ++i)
          if (a[i] + b[i] > 0) sum += (a[i] - b[i]) * (a[i] - b[i]) / (a[i] + b[i]);
        return sum;
      case HistogramDistance::emd1: {
        // In 1-D the earth mover's distance is the L1 distance of the cumulative histograms,
        // in units of the mean distance (times the bin width).
        double ca = 0, cb = 0;
        for (std::size_t i = 0; i < bins_; ++i) {
          ca += a[i];
          cb += b[i];
          sum += std::abs(ca - cb);
        }
        return sum * range_ / static_cast<double>(bins_);
      }
    }
    return sum;
  }

 private:
  std::size_t pairs_, bins_;
  double range_;
  std::uint64_t seed_;
  HistogramDistance distance_;
};

}  // namespace

SFX_PLUGIN_LIBRARY(d2, "1.0.0") {
  registrar.add(sfx::make_descriptor_plugin<D2>(
      {"d2",
       library_version,
       "D2 shape distribution: histogram of distances between random surface points (Osada et al. 2002)",
       "The D2 shape distribution of R. Osada, T. Funkhouser, B. Chazelle, D. Dobkin, \"Shape distributions\", "
       "ACM Transactions on Graphics 21(4), 2002. `pairs` pairs of points are drawn uniformly by area on the "
       "surface (a triangle by binary search in the cumulative area table, a point in it by the square-root "
       "barycentric formula); the distances |p - q| are divided by their mean and binned into `bins` equal bins "
       "on [0, `range`] (larger ratios count in the last bin); the histogram is normalised to sum 1. The draws "
       "come from one std::mt19937_64 stream seeded with `seed`, mapped to [0, 1) by sfx itself, so a mesh "
       "always gives the same histogram, on any standard library and thread count. Distance between histograms "
       "a, b: l1 = sum |a_i - b_i| (the paper's choice, default); l2 = sqrt(sum (a_i - b_i)^2); chi2 = "
       "sum (a_i - b_i)^2 / (a_i + b_i) over bins where a_i + b_i > 0; emd1 = the 1-D earth mover's distance, "
       "sum |A_i - B_i| * range / bins with A, B the cumulative histograms. Invariances: rotation, reflection "
       "and translation (distances between surface points), uniform scale (distances over their mean); "
       "independent of the tessellation up to sampling error (about sqrt(h_i / pairs) per bin).",
       {ParamSpec::integer("pairs", 200000, 1000, 10000000,
                           "number of random point pairs (time and memory, 8 bytes a pair, are linear in it; "
                           "the sampling error goes as 1/sqrt(pairs))"),
        ParamSpec::integer("bins", 64, 2, 4096, "number of histogram bins on [0, range]"),
        ParamSpec::real("range", 4.0, 0.5, 64.0,
                        "upper end of the histogram, in units of the mean distance (farther pairs go in the last bin)"),
        ParamSpec::integer("seed", 1, 0, 9007199254740992.0, "seed of the random generator (std::mt19937_64)"),
        ParamSpec::choice("distance", "l1", {"l1", "l2", "chi2", "emd1"},
                          "distance between histograms: l1, l2, chi2 or emd1 (1-D earth mover's)")}}));
}
