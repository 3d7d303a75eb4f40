// Shape descriptor `spherical-harmonics`: the rotation-invariant spherical harmonic descriptor of
// Kazhdan, Funkhouser and Rusinkiewicz (2003): the energy of each frequency band of the surface's
// voxel indicator restricted to concentric spheres.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <sfx/error.hpp>
#include <sfx/plugin.hpp>

namespace {

using namespace sfx;

constexpr double kPi = 3.14159265358979323846;

// Squared distance from p to the triangle abc (closest-point regions of Ericson, Real-Time
// Collision Detection, 5.1.5).
double squared_distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return dot(ap, ap);
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return dot(bp, bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const Vec3 e = ap - ab * (d1 / (d1 - d3));
    return dot(e, e);
  }
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return dot(cp, cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const Vec3 e = ap - ac * (d2 / (d2 - d6));
    return dot(e, e);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const Vec3 e = bp - (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    return dot(e, e);
  }
  const double denom = 1 / (va + vb + vc);
  const Vec3 e = ap - ab * (vb * denom) - ac * (vc * denom);
  return dot(e, e);
}

// Gauss-Legendre nodes and weights on [-1, 1] (Newton's method on P_n from the usual guesses).
void gauss_legendre(int n, std::vector<double>& nodes, std::vector<double>& weights) {
  nodes.assign(n, 0);
  weights.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), derivative = 1;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p1 = 1, p2 = 0;
      for (int j = 1; j <= n; ++j) {
        const double p3 = p2;
        p2 = p1;
        p1 = ((2 * j - 1) * z * p2 - (j - 1) * p3) / j;
      }
      derivative = n * (z * p1 - p2) / (z * z - 1);
      const double step = p1 / derivative;
      z -= step;
      if (std::abs(step) < 1e-15) break;
    }
    nodes[i] = z;
    weights[i] = 2 / ((1 - z * z) * derivative * derivative);
  }
}

// Normalised associated Legendre functions p(l, m) at x = cos(theta) for 0 <= m <= l < bands,
// scaled so that p(l, m)(cos theta) e^{i m phi} is orthonormal on the unit sphere. The standard
// stable recurrences: along the diagonal from p(0, 0) = 1/sqrt(4 pi), then upward in l.
// Stored at [l * bands + m].
std::vector<double> normalized_legendre(int bands, double x) {
  std::vector<double> p(static_cast<std::size_t>(bands) * bands, 0.0);
  const double s = std::sqrt(std::max(0.0, 1 - x * x));
  double pmm = std::sqrt(1 / (4 * kPi));
  for (int m = 0; m < bands; ++m) {
    if (m > 0) pmm *= -std::sqrt((2.0 * m + 1) / (2.0 * m)) * s;
    p[m * bands + m] = pmm;
    if (m + 1 < bands) p[(m + 1) * bands + m] = x * std::sqrt(2.0 * m + 3) * pmm;
    for (int l = m + 2; l < bands; ++l) {
      const double a = std::sqrt((4.0 * l * l - 1) / (static_cast<double>(l) * l - static_cast<double>(m) * m));
      const double b = std::sqrt((static_cast<double>(l - 1) * (l - 1) - static_cast<double>(m) * m) /
                                 (4.0 * (l - 1) * (l - 1) - 1));
      p[l * bands + m] = a * (x * p[(l - 1) * bands + m] - b * p[(l - 2) * bands + m]);
    }
  }
  return p;
}

class SphericalHarmonics final : public ShapeDescriptor {
 public:
  explicit SphericalHarmonics(const Params& params)
      : grid_(static_cast<int>(params.get_int("grid"))),
        shells_(static_cast<int>(params.get_int("shells"))),
        bands_(static_cast<int>(params.get_int("bands"))),
        width_(params.get_real("width")) {
    // Quadrature fine enough for the voxel grid on the outermost sphere and exact for products of
    // harmonics up to the highest band: Gauss-Legendre in cos(theta), uniform in phi.
    theta_count_ = std::max(grid_, 2 * bands_);
    phi_count_ = 2 * theta_count_;
    std::vector<double> x;
    gauss_legendre(theta_count_, x, theta_weights_);
    for (double& w : theta_weights_) w *= 2 * kPi / phi_count_;  // the phi rule's weight folded in
    legendre_.reserve(theta_count_);
    directions_.reserve(static_cast<std::size_t>(theta_count_) * phi_count_);
    cos_.assign(static_cast<std::size_t>(bands_) * phi_count_, 0);
    sin_.assign(static_cast<std::size_t>(bands_) * phi_count_, 0);
    for (int i = 0; i < phi_count_; ++i) {
      const double phi = 2 * kPi * i / phi_count_;
      for (int m = 0; m < bands_; ++m) {
        cos_[m * phi_count_ + i] = std::cos(m * phi);
        sin_[m * phi_count_ + i] = std::sin(m * phi);
      }
    }
    for (int j = 0; j < theta_count_; ++j) {
      legendre_.push_back(normalized_legendre(bands_, x[j]));
      const double s = std::sqrt(std::max(0.0, 1 - x[j] * x[j]));
      for (int i = 0; i < phi_count_; ++i) {
        const double phi = 2 * kPi * i / phi_count_;
        directions_.push_back({s * std::cos(phi), s * std::sin(phi), x[j]});
      }
    }
  }

  std::vector<double> evaluate(const TriangleMesh& mesh, const MeshContext&) const override {
    const std::vector<double> grid = voxel_indicator(mesh);
    std::vector<double> feature(static_cast<std::size_t>(shells_) * bands_, 0.0);
    std::vector<double> values(phi_count_);
    // Fourier sums over phi of one theta row: [j][m] for cos and sin.
    std::vector<double> fc(static_cast<std::size_t>(theta_count_) * bands_), fs(fc.size());
    for (int k = 0; k < shells_; ++k) {
      const double radius = kOuterRadius * (k + 1) / shells_;
      for (int j = 0; j < theta_count_; ++j) {
        for (int i = 0; i < phi_count_; ++i)
          values[i] = interpolate(grid, directions_[static_cast<std::size_t>(j) * phi_count_ + i] * radius);
        for (int m = 0; m < bands_; ++m) {
          double c = 0, s = 0;
          const double* cm = &cos_[static_cast<std::size_t>(m) * phi_count_];
          const double* sm = &sin_[static_cast<std::size_t>(m) * phi_count_];
          for (int i = 0; i < phi_count_; ++i) {
            c += values[i] * cm[i];
            s += values[i] * sm[i];
          }
          fc[j * bands_ + m] = c * theta_weights_[j];
          fs[j * bands_ + m] = s * theta_weights_[j];
        }
      }
      // |f_l|^2 = sum over m of |<f, Y_lm>|^2 = c_l0^2 + 2 sum_{m>0} (C_lm^2 + S_lm^2).
      for (int l = 0; l < bands_; ++l) {
        double energy = 0;
        for (int m = 0; m <= l; ++m) {
          double c = 0, s = 0;
          for (int j = 0; j < theta_count_; ++j) {
            const double p = legendre_[j][l * bands_ + m];
            c += p * fc[j * bands_ + m];
            s += p * fs[j * bands_ + m];
          }
          energy += (m == 0 ? 1.0 : 2.0) * (c * c + s * s);
        }
        feature[static_cast<std::size_t>(k) * bands_ + l] = std::sqrt(energy);
      }
    }
    return feature;
  }

  double distance(const std::vector<double>& a, const std::vector<double>& b) const override {
    const std::size_t size = static_cast<std::size_t>(shells_) * bands_;
    if (a.size() != size || b.size() != size)
      throw PluginError("spherical-harmonics: cannot compare descriptors of " + std::to_string(a.size()) + " and " +
                        std::to_string(b.size()) + " values with one of shells x bands = " + std::to_string(shells_) +
                        " x " + std::to_string(bands_) + " = " + std::to_string(size) +
                        "; both must come from this descriptor's evaluate()");
    double sum = 0;
    for (std::size_t i = 0; i < size; ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(sum);
  }

 private:
  // In normalised coordinates (centroid at 0, RMS radius 1) the outermost sphere has radius 2.
  static constexpr double kOuterRadius = 2.0;

  int pad() const { return static_cast<int>(std::ceil(width_)) + 1; }
  int side() const { return grid_ + 2 * pad(); }
  double voxel() const { return 2 * kOuterRadius / grid_; }
  // Continuous grid coordinate of x: voxel centres at integers.
  double grid_coordinate(double x) const { return (x + kOuterRadius) / voxel() + pad() - 0.5; }

  // g(d) = (1 - d^2/b^2)^2 for d < b (d: distance to the surface, b = width voxels), 0 beyond, at
  // the voxel centres, the surface translated to its area-weighted centroid and scaled to RMS 1.
  std::vector<double> voxel_indicator(const TriangleMesh& mesh) const {
    double area = 0;
    Vec3 centroid{0, 0, 0};
    for (const Triangle& t : mesh.triangles) {
      const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
      const double ta = triangle_area(a, b, c);
      area += ta;
      centroid += (a + b + c) * (ta / 3);
    }
    if (mesh.triangles.empty() || !(area > 0) || !std::isfinite(area))
      throw PluginError("spherical-harmonics: mesh '" + mesh.source + "' has " + std::to_string(mesh.triangles.size()) +
                        " triangles and surface area " + std::to_string(area) +
                        "; the descriptor needs a surface of positive, finite area");
    centroid = centroid / area;
    // Mean of |x - centroid|^2 over the surface, exact per triangle: (|a|^2+|b|^2+|c|^2+a.b+b.c+c.a)/6.
    double second_moment = 0;
    for (const Triangle& t : mesh.triangles) {
      const Vec3 a = mesh.vertices[t[0]] - centroid, b = mesh.vertices[t[1]] - centroid,
                 c = mesh.vertices[t[2]] - centroid;
      second_moment +=
          triangle_area(a, b, c) * (dot(a, a) + dot(b, b) + dot(c, c) + dot(a, b) + dot(b, c) + dot(c, a)) / 6;
    }
    const double rms = std::sqrt(second_moment / area);
    if (!(rms > 0) || !std::isfinite(rms))
      throw PluginError("spherical-harmonics: mesh '" + mesh.source + "' has RMS radius " + std::to_string(rms) +
                        " about its centroid; the surface must not collapse to a point");

    const int n = side();
    const double h = voxel(), band = width_ * h, band2 = band * band;
    std::vector<double> d2(static_cast<std::size_t>(n) * n * n, band2);
    std::vector<Vec3> points(mesh.vertices.size());
    for (std::size_t v = 0; v < points.size(); ++v) points[v] = (mesh.vertices[v] - centroid) / rms;
    auto index_range = [&](double lo, double hi, int& first, int& last) {
      first = std::max(0, static_cast<int>(std::ceil(grid_coordinate(lo - band))));
      last = std::min(n - 1, static_cast<int>(std::floor(grid_coordinate(hi + band))));
    };
    // The minimum over triangles does not depend on their order: the grid is deterministic.
    for (const Triangle& t : mesh.triangles) {
      const Vec3 &a = points[t[0]], &b = points[t[1]], &c = points[t[2]];
      int first[3], last[3];
      bool inside = true;
      for (int axis = 0; axis < 3; ++axis) {
        const double lo = std::min({a[axis], b[axis], c[axis]}), hi = std::max({a[axis], b[axis], c[axis]});
        if (hi + band < -kOuterRadius - pad() * h || lo - band > kOuterRadius + pad() * h) inside = false;
        index_range(lo, hi, first[axis], last[axis]);
        if (first[axis] > last[axis]) inside = false;
      }
      if (!inside) continue;
      Vec3 normal = cross(b - a, c - a);
      const double length = norm(normal);
      const bool planar_test = length > 0;
      if (planar_test) normal = normal / length;
      for (int iz = first[2]; iz <= last[2]; ++iz)
        for (int iy = first[1]; iy <= last[1]; ++iy)
          for (int ix = first[0]; ix <= last[0]; ++ix) {
            const Vec3 p{centre(ix), centre(iy), centre(iz)};
            if (planar_test) {
              const double offset = dot(normal, p - a);
              if (offset * offset >= band2) continue;  // farther than the band from the plane
            }
            double& slot = d2[(static_cast<std::size_t>(iz) * n + iy) * n + ix];
            const double e = squared_distance_to_triangle(p, a, b, c);
            if (e < slot) slot = e;
          }
    }
    for (double& value : d2) {
      const double u = 1 - value / band2;
      value = u > 0 ? u * u : 0.0;
    }
    return d2;
  }

  double centre(int index) const { return -kOuterRadius + (index - pad() + 0.5) * voxel(); }

  // Trilinear interpolation of the voxel values at p (|p| <= kOuterRadius, inside the padding).
  double interpolate(const std::vector<double>& grid, const Vec3& p) const {
    const int n = side();
    double u[3];
    int i0[3];
    for (int axis = 0; axis < 3; ++axis) {
      const double g = grid_coordinate(p[axis]);
      i0[axis] = std::min(n - 2, std::max(0, static_cast<int>(std::floor(g))));
      u[axis] = std::min(1.0, std::max(0.0, g - i0[axis]));
    }
    auto at = [&](int dx, int dy, int dz) {
      return grid[(static_cast<std::size_t>(i0[2] + dz) * n + (i0[1] + dy)) * n + (i0[0] + dx)];
    };
    const double c00 = at(0, 0, 0) * (1 - u[0]) + at(1, 0, 0) * u[0];
    const double c10 = at(0, 1, 0) * (1 - u[0]) + at(1, 1, 0) * u[0];
    const double c01 = at(0, 0, 1) * (1 - u[0]) + at(1, 0, 1) * u[0];
    const double c11 = at(0, 1, 1) * (1 - u[0]) + at(1, 1, 1) * u[0];
    const double c0 = c00 * (1 - u[1]) + c10 * u[1];
    const double c1 = c01 * (1 - u[1]) + c11 * u[1];
    return c0 * (1 - u[2]) + c1 * u[2];
  }

  int grid_, shells_, bands_;
  double width_;
  int theta_count_ = 0, phi_count_ = 0;
  std::vector<double> theta_weights_;          // Gauss-Legendre weight times 2 pi / phi_count_
  std::vector<std::vector<double>> legendre_;  // per theta node: normalized_legendre(bands_, cos theta)
  std::vector<Vec3> directions_;               // unit vectors, theta-major
  std::vector<double> cos_, sin_;              // cos(m phi_i), sin(m phi_i) at [m * phi_count_ + i]
};

}  // namespace

SFX_PLUGIN_LIBRARY(spherical_harmonics, "1.0.0") {
  registrar.add(sfx::make_descriptor_plugin<SphericalHarmonics>(
      {"spherical-harmonics",
       library_version,
       "rotation-invariant spherical harmonic descriptor (Kazhdan, Funkhouser, Rusinkiewicz 2003)",
       "The rotation-invariant spherical harmonic representation of M. Kazhdan, T. Funkhouser, S. Rusinkiewicz, "
       "\"Rotation invariant spherical harmonic representation of 3D shape descriptors\", Symposium on Geometry "
       "Processing 2003. The surface is translated to its area-weighted centroid and scaled so that the RMS "
       "distance of its points to the centroid is 1 (the paper scales the mean distance of occupied voxels to "
       "R/2; the RMS has an exact closed form per triangle). It is rasterised into a grid of `grid`^3 voxels "
       "spanning the ball of radius R = 2 (twice the RMS radius, as the paper's R is twice its mean radius) as a "
       "smooth indicator of the surface: g(d) = (1 - d^2/b^2)^2 at each voxel centre, d its exact distance to "
       "the nearest triangle, b = `width` voxels (about the paper's 'within one voxel width of a polygon'). "
       "The grid, trilinearly interpolated, is restricted to `shells` concentric spheres of radii R k / shells, "
       "k = 1..shells (surface beyond R is ignored, as in the paper); on each sphere the coefficients of the "
       "real orthonormal spherical harmonics of degrees l = 0..bands-1 are computed by quadrature "
       "(max(grid, 2 bands) Gauss-Legendre nodes in cos(theta) times twice as many uniform nodes in phi; "
       "normalised associated Legendre functions by their stable three-term recurrences), and the L2 norm of "
       "each degree's 2l+1 coefficients is kept. The descriptor is the shells x bands vector of these norms "
       "(shell-major); distance: Euclidean (L2). Invariances: rotation and reflection by construction (the norm "
       "of each band is invariant; in practice up to the voxel grid's resolution), translation (centroid), "
       "uniform scale (RMS radius). Deterministic and independent of triangle order.",
       {ParamSpec::integer("grid", 64, 8, 128, "voxels along the diameter of the outermost sphere (the paper: 64)"),
        ParamSpec::integer("shells", 32, 1, 128, "number of concentric spheres (the paper: 32)"),
        ParamSpec::integer("bands", 16, 1, 64, "number of frequencies l = 0..bands-1 per sphere (the paper: 16)"),
        ParamSpec::real("width", 2.0, 0.5, 8.0,
                        "half-width b of the smooth surface indicator, in voxels (wider: smoother and more robust, "
                        "but each triangle visits ~(2 width + 1)^3 voxels)")}}));
}
