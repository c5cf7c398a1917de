#pragma once
/// Particle size distributions for sample preparation (DESIGN §1.2): a normal distribution of
/// diameters truncated to [d_min, d_max], or a sieve curve (size vs percent passing) scaled by
/// an up-scaling factor (the paper: 15× D50 for the pullout sand, 20× for the footing sand).
///
/// Sampling is reproducible across standard libraries: uniforms are formed from the raw bits
/// of std::mt19937_64 (whose sequence the C++ standard fixes) and every transform (Box-Muller,
/// inverse CDFs) is written out here, so no std::*_distribution (whose output is
/// implementation-defined) is involved. What remains platform-dependent is the last bit of
/// std::log, std::cos and std::sqrt in the transforms.
#include <cstdint>
#include <random>
#include <vector>

#include "fedem/core/types.hpp"

namespace fedem::de {

/// Uniform double in [0, 1) from the top 53 bits of one 64-bit draw.
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// How a sieve curve's percentages are read.
enum class SieveBasis {
  kMass,    ///< percent passing by mass (what a sieve analysis measures)
  kNumber,  ///< percent passing by particle count
};

/// A distribution of particle diameters [m]. Build with truncated_normal() or sieve_curve().
class SizeDistribution {
 public:
  /// Normal distribution of diameters (by number) with mean `mean` and standard deviation
  /// `std_dev` [m], truncated to [d_min, d_max] by rejection. Throws InputError on d_min <= 0,
  /// d_min >= d_max, std_dev < 0, or a truncation window holding less than 1e-4 of the
  /// normal's probability (rejection would be hopeless). std_dev = 0 gives the constant mean.
  static SizeDistribution truncated_normal(double mean, double std_dev, double d_min, double d_max);

  /// Sieve curve: sieve sizes [m] (strictly increasing) with the cumulative percent passing at
  /// each (non-decreasing, from 0 at the first size to 100 at the last), every size multiplied
  /// by `scale` (the up-scaling factor, ≥ 1 usually). Between two sieves the cumulative curve
  /// is linear in diameter on the stated basis; on the mass basis the number density inside a
  /// class is therefore ∝ d⁻³. Throws InputError naming the offending entry.
  static SizeDistribution sieve_curve(std::vector<double> sizes, std::vector<double> percent_passing,
                                      double scale = 1.0, SieveBasis basis = SieveBasis::kMass);

  /// One diameter [m].
  [[nodiscard]] double sample(std::mt19937_64& rng) const;
  /// n diameters [m] from a generator seeded with `seed` (same seed, same list).
  [[nodiscard]] std::vector<double> sample(Index n, std::uint64_t seed) const;
  /// Diameters [m] drawn until their summed sphere volume reaches `solid_volume` [m³], then all
  /// scaled by one common factor (within about 1/n of 1) so the sum is exactly `solid_volume`;
  /// the bounds d_min and d_max may be crossed by that factor.
  [[nodiscard]] std::vector<double> sample_volume(double solid_volume, std::uint64_t seed) const;

  [[nodiscard]] double min_diameter() const { return d_min_; }  ///< smallest possible [m]
  [[nodiscard]] double max_diameter() const { return d_max_; }  ///< largest possible [m]
  /// Diameter below which `percent` of the particles by number lie (the inverse CDF) [m].
  /// For a truncated normal this is evaluated by bisection on the CDF.
  [[nodiscard]] double quantile(double percent) const;
  /// Mean sphere volume E[π d³/6] [m³] by numerical integration of the number density.
  [[nodiscard]] double mean_volume() const;

 private:
  enum class Kind { kNormal, kSieve };
  SizeDistribution() = default;
  [[nodiscard]] double cdf(double d) const;  // by number

  Kind kind_ = Kind::kNormal;
  double d_min_ = 0.0, d_max_ = 0.0;
  // Normal.
  double mean_ = 0.0, std_ = 0.0;
  // Sieve: class edges and the cumulative number fraction at each edge.
  std::vector<double> edges_;
  std::vector<double> number_cdf_;
  SieveBasis basis_ = SieveBasis::kMass;
};

}  // namespace fedem::de
