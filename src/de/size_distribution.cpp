#include "fedem/de/size_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "fedem/core/error.hpp"

namespace fedem::de {
namespace {

/// Standard normal CDF Φ(x).
double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

/// Standard normal deviate by the Box-Muller transform (cosine branch).
double standard_normal(std::mt19937_64& rng) {
  const double u1 = 1.0 - uniform01(rng);  // (0, 1]: the logarithm stays finite
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

[[noreturn]] void bad(const std::string& what) { throw InputError("size distribution: " + what); }

}  // namespace

SizeDistribution SizeDistribution::truncated_normal(double mean, double std_dev, double d_min, double d_max) {
  if (!(std::isfinite(mean) && std::isfinite(std_dev) && std::isfinite(d_min) && std::isfinite(d_max)))
    bad("mean, standard deviation and truncation bounds must be finite");
  if (!(d_min > 0.0)) bad("truncation bound d_min must be > 0");
  if (!(d_min < d_max)) bad("truncation bounds need d_min < d_max");
  if (!(std_dev >= 0.0)) bad("standard deviation must be >= 0");
  if (std_dev == 0.0) {
    if (!(mean >= d_min && mean <= d_max)) bad("with zero standard deviation the mean must lie in [d_min, d_max]");
  } else {
    const double mass = normal_cdf((d_max - mean) / std_dev) - normal_cdf((d_min - mean) / std_dev);
    if (!(mass >= 1e-4)) {
      std::ostringstream s;
      s << "truncation window [" << d_min << ", " << d_max << "] m holds only " << mass
        << " of the normal's probability (mean " << mean << " m, std " << std_dev << " m)";
      bad(s.str());
    }
  }
  SizeDistribution d;
  d.kind_ = Kind::kNormal;
  d.mean_ = mean;
  d.std_ = std_dev;
  d.d_min_ = d_min;
  d.d_max_ = d_max;
  return d;
}

SizeDistribution SizeDistribution::sieve_curve(std::vector<double> sizes, std::vector<double> percent_passing,
                                               double scale, SieveBasis basis) {
  if (sizes.size() < 2) bad("a sieve curve needs at least two sizes");
  if (sizes.size() != percent_passing.size()) bad("a sieve curve needs one percent-passing value per size");
  if (!(scale > 0.0 && std::isfinite(scale))) bad("up-scaling factor must be finite and > 0");
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    const std::string at = "sieve entry " + std::to_string(k);
    if (!(sizes[k] > 0.0 && std::isfinite(sizes[k]))) bad(at + ": size must be finite and > 0");
    if (k > 0 && !(sizes[k] > sizes[k - 1])) bad(at + ": sizes must increase strictly");
    if (!(percent_passing[k] >= 0.0 && percent_passing[k] <= 100.0)) bad(at + ": percent passing must be in [0, 100]");
    if (k > 0 && percent_passing[k] < percent_passing[k - 1]) bad(at + ": percent passing must not decrease");
  }
  if (percent_passing.front() != 0.0) bad("the first sieve size must pass 0 % (the smallest particle)");
  if (percent_passing.back() != 100.0) bad("the last sieve size must pass 100 % (the largest particle)");

  SizeDistribution d;
  d.kind_ = Kind::kSieve;
  d.basis_ = basis;
  d.edges_.resize(sizes.size());
  for (std::size_t k = 0; k < sizes.size(); ++k) d.edges_[k] = scale * sizes[k];
  // Number weight of each class. Mass basis: the mass density per unit diameter is constant in
  // a class, m_k / (b − a); the number density is that over the particle mass ∝ d³, whose
  // integral over [a, b] is m_k / (b − a) · (a⁻² − b⁻²) / 2.
  std::vector<double> weight(sizes.size() - 1);
  for (std::size_t k = 0; k + 1 < sizes.size(); ++k) {
    const double a = d.edges_[k], b = d.edges_[k + 1];
    const double fraction = 0.01 * (percent_passing[k + 1] - percent_passing[k]);
    weight[k] = basis == SieveBasis::kNumber ? fraction : fraction / (b - a) * 0.5 * (1.0 / (a * a) - 1.0 / (b * b));
  }
  double total = 0.0;
  for (double w : weight) total += w;
  d.number_cdf_.assign(sizes.size(), 0.0);
  double acc = 0.0;
  for (std::size_t k = 0; k + 1 < sizes.size(); ++k) {
    acc += weight[k];
    d.number_cdf_[k + 1] = acc / total;
  }
  d.number_cdf_.back() = 1.0;
  d.d_min_ = d.edges_.front();
  d.d_max_ = d.edges_.back();
  return d;
}

double SizeDistribution::sample(std::mt19937_64& rng) const {
  if (kind_ == Kind::kNormal) {
    if (std_ == 0.0) return mean_;
    for (;;) {  // rejection: the window holds ≥ 1e-4 of the probability (checked at construction)
      const double x = mean_ + std_ * standard_normal(rng);
      if (x >= d_min_ && x <= d_max_) return x;
    }
  }
  // Sieve: pick the class by its number fraction, then invert the in-class CDF.
  const double u = uniform01(rng);
  const auto it = std::upper_bound(number_cdf_.begin(), number_cdf_.end(), u);
  const auto k = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - number_cdf_.begin() - 1, 0,
                                                                     static_cast<std::ptrdiff_t>(edges_.size()) - 2));
  const double a = edges_[k], b = edges_[k + 1];
  const double v = uniform01(rng);
  if (basis_ == SieveBasis::kNumber) return a + v * (b - a);
  // Number density ∝ d⁻³ on [a, b]: F(d) = (a⁻² − d⁻²) / (a⁻² − b⁻²).
  const double ia2 = 1.0 / (a * a), ib2 = 1.0 / (b * b);
  return 1.0 / std::sqrt(ia2 - v * (ia2 - ib2));
}

std::vector<double> SizeDistribution::sample(Index n, std::uint64_t seed) const {
  if (n < 0) bad("cannot draw a negative number of diameters");
  std::mt19937_64 rng(seed);
  std::vector<double> out(static_cast<std::size_t>(n));
  for (double& d : out) d = sample(rng);
  return out;
}

std::vector<double> SizeDistribution::sample_volume(double solid_volume, std::uint64_t seed) const {
  if (!(solid_volume > 0.0 && std::isfinite(solid_volume))) bad("solid volume to fill must be finite and > 0");
  std::mt19937_64 rng(seed);
  std::vector<double> out;
  double sum = 0.0;  // Σ π d³ / 6
  while (sum < solid_volume) {
    const double d = sample(rng);
    const double v = std::numbers::pi / 6.0 * d * d * d;
    // Keep the last draw only if it brings the sum closer to the target.
    if (sum + v > solid_volume && solid_volume - sum < sum + v - solid_volume && !out.empty()) break;
    out.push_back(d);
    sum += v;
  }
  const double factor = std::cbrt(solid_volume / sum);
  for (double& d : out) d *= factor;
  return out;
}

double SizeDistribution::cdf(double d) const {
  if (d <= d_min_) return 0.0;
  if (d >= d_max_) return 1.0;
  if (kind_ == Kind::kNormal) {
    if (std_ == 0.0) return d >= mean_ ? 1.0 : 0.0;
    const double lo = normal_cdf((d_min_ - mean_) / std_);
    const double hi = normal_cdf((d_max_ - mean_) / std_);
    return (normal_cdf((d - mean_) / std_) - lo) / (hi - lo);
  }
  const auto it = std::upper_bound(edges_.begin(), edges_.end(), d);
  const auto k = static_cast<std::size_t>(it - edges_.begin() - 1);
  const double a = edges_[k], b = edges_[k + 1];
  const double t = basis_ == SieveBasis::kNumber ? (d - a) / (b - a)
                                                  : (1.0 / (a * a) - 1.0 / (d * d)) / (1.0 / (a * a) - 1.0 / (b * b));
  return number_cdf_[k] + t * (number_cdf_[k + 1] - number_cdf_[k]);
}

double SizeDistribution::quantile(double percent) const {
  if (!(percent >= 0.0 && percent <= 100.0)) bad("quantile percent must be in [0, 100]");
  if (kind_ == Kind::kNormal && std_ == 0.0) return mean_;
  const double target = 0.01 * percent;
  double lo = d_min_, hi = d_max_;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * d_max_; ++it) {
    const double mid = 0.5 * (lo + hi);
    (cdf(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double SizeDistribution::mean_volume() const {
  if (kind_ == Kind::kNormal && std_ == 0.0) return std::numbers::pi / 6.0 * mean_ * mean_ * mean_;
  // E[d³] = d_max³ − ∫ 3 d² F(d) dd over [d_min, d_max] (by parts), composite Simpson.
  constexpr int kIntervals = 4000;  // even
  const double h = (d_max_ - d_min_) / kIntervals;
  double s = 0.0;
  for (int k = 0; k <= kIntervals; ++k) {
    const double d = d_min_ + k * h;
    const double w = (k == 0 || k == kIntervals) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    s += w * 3.0 * d * d * cdf(d);
  }
  const double moment3 = d_max_ * d_max_ * d_max_ - s * h / 3.0;
  return std::numbers::pi / 6.0 * moment3;
}

}  // namespace fedem::de
