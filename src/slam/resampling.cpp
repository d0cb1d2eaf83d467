#include "active_object_search/slam/resampling.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aos {
namespace slam {

std::vector<double> normalizeLogWeights(const std::vector<double>& log_weights, double ogain) {
  if (log_weights.empty()) return {};
  if (!(ogain > 0.0)) throw std::invalid_argument("normalizeLogWeights: ogain must be > 0");
  const double gain = 1.0 / (ogain * static_cast<double>(log_weights.size()));
  const double lmax = *std::max_element(log_weights.begin(), log_weights.end());
  std::vector<double> w(log_weights.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    w[i] = std::exp(gain * (log_weights[i] - lmax));
    sum += w[i];
  }
  for (double& x : w) x /= sum;
  return w;
}

double effectiveSampleSize(const std::vector<double>& weights) {
  double sq = 0.0;
  for (double w : weights) sq += w * w;
  return sq > 0.0 ? 1.0 / sq : 0.0;
}

std::vector<std::size_t> systematicResample(const std::vector<double>& weights,
                                            std::mt19937_64& rng) {
  const std::size_t n = weights.size();
  std::vector<std::size_t> out;
  if (n == 0) return out;
  double total = 0.0;
  for (double w : weights) {
    if (!(w >= 0.0) || !std::isfinite(w))
      throw std::invalid_argument("systematicResample: weights must be finite and >= 0");
    total += w;
  }
  if (!(total > 0.0)) throw std::invalid_argument("systematicResample: weights sum to zero");
  out.reserve(n);
  const double step = total / static_cast<double>(n);
  std::uniform_real_distribution<double> u(0.0, step);
  double target = u(rng);
  double cumulative = weights[0];
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (target > cumulative && j + 1 < n) cumulative += weights[++j];
    out.push_back(j);
    target += step;
  }
  return out;
}

}  // namespace slam
}  // namespace aos
