#include "fedem/de/size_distribution.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "fedem/core/error.hpp"

using namespace fedem::de;

namespace {

double phi(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi); }
double Phi(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double std_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// Statistical tolerances below are 5 standard errors of the estimate for the sample size used:
// a correct sampler fails with probability below 1e-6 (and, seeded, it never flakes).
constexpr double kSigmas = 5.0;

}  // namespace

TEST(SizeDistribution, GeneratorAndUniformsAreStandardDefined) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64 is fixed by the
  // C++ standard, so the raw bits (and uniform01, a shift and a scale of them) are portable.
  std::mt19937_64 rng;
  rng.discard(9999);
  EXPECT_EQ(rng(), 9981545732273789042ULL);
  std::mt19937_64 a(7), b(7);
  const double u = uniform01(a);
  EXPECT_EQ(u, static_cast<double>(b() >> 11) / 9007199254740992.0);
  EXPECT_GE(u, 0.0);
  EXPECT_LT(u, 1.0);
}

TEST(SizeDistribution, TruncatedNormalMomentsMatchTheAnalyticalOnes) {
  // The pullout sand of the paper: mean 5.1 mm, std 1.0 mm; truncated at ±2 std.
  const double mu = 5.1e-3, sigma = 1.0e-3, a = 3.1e-3, b = 7.1e-3;
  const auto dist = SizeDistribution::truncated_normal(mu, sigma, a, b);
  const int n = 200000;
  const auto d = dist.sample(n, 42);
  ASSERT_EQ(d.size(), static_cast<std::size_t>(n));

  // Moments of the normal truncated to [a, b] (Johnson, Kotz & Balakrishnan).
  const double al = (a - mu) / sigma, be = (b - mu) / sigma, z = Phi(be) - Phi(al);
  const double shift = (phi(al) - phi(be)) / z;
  const double mean = mu + sigma * shift;
  const double var = sigma * sigma * (1.0 + (al * phi(al) - be * phi(be)) / z - shift * shift);
  const double sd = std::sqrt(var);

  // Standard error of the mean sd/√n; of the standard deviation ≤ sd/√(2n) for a
  // distribution with kurtosis ≤ 3 (the truncated normal's is below 3).
  EXPECT_NEAR(mean_of(d), mean, kSigmas * sd / std::sqrt(n));
  EXPECT_NEAR(std_of(d), sd, kSigmas * sd / std::sqrt(2.0 * n));
  EXPECT_LT(sd, sigma);  // truncation narrows the distribution

  // Truncation: nothing outside [a, b]; the tails are populated up to the bounds (the density
  // at a bound is φ(2)/(Z σ) ≈ 57 /m·mm⁻¹, so ~570 of 2e5 samples lie within 0.05 mm of it).
  const auto [lo, hi] = std::minmax_element(d.begin(), d.end());
  EXPECT_GE(*lo, a);
  EXPECT_LE(*hi, b);
  EXPECT_LT(*lo, a + 0.05e-3);
  EXPECT_GT(*hi, b - 0.05e-3);

  // Kolmogorov-Smirnov against the truncated normal CDF: critical value 1.95/√n (0.1 %).
  std::vector<double> sorted = d;
  std::sort(sorted.begin(), sorted.end());
  double ks = 0.0;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const double f = (Phi((sorted[i] - mu) / sigma) - Phi(al)) / z;
    ks = std::max({ks, std::abs(f - static_cast<double>(i) / n), std::abs(f - static_cast<double>(i + 1) / n)});
  }
  EXPECT_LT(ks, 1.95 / std::sqrt(n));

  // The analytical mean volume E[π d³/6] of the class agrees with the sample's (5 SE).
  std::vector<double> vol(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) vol[i] = std::numbers::pi / 6.0 * d[i] * d[i] * d[i];
  EXPECT_NEAR(dist.mean_volume(), mean_of(vol), kSigmas * std_of(vol) / std::sqrt(n));
  // Quantile inverts the CDF: the median of a symmetric truncation is the mean.
  EXPECT_NEAR(dist.quantile(50.0), mu, 1e-12);
}

TEST(SizeDistribution, SeededSamplingIsReproducible) {
  const auto dist = SizeDistribution::truncated_normal(10.2e-3, 2.0e-3, 6.2e-3, 14.2e-3);
  EXPECT_EQ(dist.sample(1000, 3), dist.sample(1000, 3));
  EXPECT_NE(dist.sample(1000, 3), dist.sample(1000, 4));
}

TEST(SizeDistribution, ZeroStandardDeviationGivesTheMean) {
  const auto dist = SizeDistribution::truncated_normal(4e-3, 0.0, 3e-3, 5e-3);
  for (double d : dist.sample(100, 1)) EXPECT_EQ(d, 4e-3);
  EXPECT_DOUBLE_EQ(dist.mean_volume(), std::numbers::pi / 6.0 * 64e-9);
}

TEST(SizeDistribution, SieveCurveByNumberReproducesPercentPassing) {
  const std::vector<double> sizes{1e-3, 2e-3, 4e-3};
  const std::vector<double> passing{0.0, 30.0, 100.0};
  const auto dist = SizeDistribution::sieve_curve(sizes, passing, 1.0, SieveBasis::kNumber);
  const int n = 100000;
  const auto d = dist.sample(n, 5);
  const double below = static_cast<double>(std::count_if(d.begin(), d.end(), [](double x) { return x < 2e-3; })) / n;
  EXPECT_NEAR(below, 0.30, kSigmas * std::sqrt(0.3 * 0.7 / n));  // binomial standard error
  // Within a class the curve is linear in size: the class midpoint splits it evenly.
  const double below_mid = static_cast<double>(std::count_if(d.begin(), d.end(), [](double x) { return x < 3e-3; })) / n;
  const double p_mid = 0.30 + 0.35;
  EXPECT_NEAR(below_mid, p_mid, kSigmas * std::sqrt(p_mid * (1 - p_mid) / n));
  for (double x : d) {
    ASSERT_GE(x, 1e-3);
    ASSERT_LE(x, 4e-3);
  }
}

TEST(SizeDistribution, SieveCurveByMassIsUpScaledAndMatchesMassFractions) {
  // A fine silica sand curve with D50 = 0.34 mm (by mass), up-scaled 15× as in the paper's
  // pullout test: the sample's mass-median diameter must be 15 × 0.34 = 5.1 mm.
  const std::vector<double> sizes{0.15e-3, 0.25e-3, 0.34e-3, 0.5e-3, 0.85e-3};
  const std::vector<double> passing{0.0, 20.0, 50.0, 85.0, 100.0};
  const double scale = 15.0;
  const auto dist = SizeDistribution::sieve_curve(sizes, passing, scale, SieveBasis::kMass);
  EXPECT_DOUBLE_EQ(dist.min_diameter(), scale * sizes.front());
  EXPECT_DOUBLE_EQ(dist.max_diameter(), scale * sizes.back());
  const int n = 200000;
  const auto d = dist.sample(n, 11);

  // Mass fraction passing each scaled sieve. The ratio estimator Σ w 1{d<s} / Σ w (w = d³) has
  // a standard error √(Σ w² (1{d<s} − P)²) / Σ w (delta method), evaluated on the sample.
  double total = 0.0;
  for (double x : d) total += x * x * x;
  for (std::size_t k = 1; k + 1 < sizes.size(); ++k) {
    const double s = scale * sizes[k], p = passing[k] / 100.0;
    double below = 0.0, var = 0.0;
    for (double x : d) {
      const double w = x * x * x;
      const double ind = x < s ? 1.0 : 0.0;
      below += w * ind;
      var += w * w * (ind - p) * (ind - p);
    }
    EXPECT_NEAR(below / total, p, kSigmas * std::sqrt(var) / total) << "sieve " << s;
  }
  // Mass basis means many more small grains than the percentages suggest by count.
  const double count_below_d50 =
      static_cast<double>(std::count_if(d.begin(), d.end(), [&](double x) { return x < scale * 0.34e-3; })) / n;
  EXPECT_GT(count_below_d50, 0.5);
}

TEST(SizeDistribution, SampleVolumeFillsTheVolumeExactly) {
  const auto dist = SizeDistribution::truncated_normal(5.1e-3, 1.0e-3, 3.1e-3, 7.1e-3);
  const double target = 1e-4;  // m³: about 1300 spheres
  const auto d = dist.sample_volume(target, 9);
  double v = 0.0;
  for (double x : d) v += std::numbers::pi / 6.0 * x * x * x;
  EXPECT_NEAR(v, target, 1e-12 * target);
  // The common factor is within the last sphere's share of 1: the list is the plain draw.
  const auto raw = dist.sample(static_cast<fedem::Index>(d.size()), 9);
  EXPECT_NEAR(d.front() / raw.front(), 1.0, 2.0 / static_cast<double>(d.size()));
}

TEST(SizeDistribution, BadInputThrowsInputError) {
  using fedem::InputError;
  EXPECT_THROW(SizeDistribution::truncated_normal(5e-3, 1e-3, 0.0, 7e-3), InputError);
  EXPECT_THROW(SizeDistribution::truncated_normal(5e-3, 1e-3, 7e-3, 3e-3), InputError);
  EXPECT_THROW(SizeDistribution::truncated_normal(5e-3, -1e-3, 3e-3, 7e-3), InputError);
  EXPECT_THROW(SizeDistribution::truncated_normal(5e-3, 1e-4, 7e-3, 8e-3), InputError);  // 20 std away
  EXPECT_THROW(SizeDistribution::sieve_curve({1e-3, 2e-3}, {0.0, 90.0}), InputError);   // not 100 %
  EXPECT_THROW(SizeDistribution::sieve_curve({2e-3, 1e-3}, {0.0, 100.0}), InputError);  // decreasing
  EXPECT_THROW(SizeDistribution::sieve_curve({1e-3, 2e-3, 3e-3}, {0.0, 60.0, 50.0}), InputError);
  EXPECT_THROW(SizeDistribution::sieve_curve({1e-3, 2e-3}, {0.0, 100.0}, 0.0), InputError);
}
