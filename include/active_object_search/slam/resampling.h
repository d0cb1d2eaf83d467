// Importance weights and adaptive resampling of the particle filter.
#pragma once

#include <cstddef>
#include <random>
#include <vector>

namespace aos {
namespace slam {

/// Normalised weights from accumulated log-likelihoods, smoothed as GMapping does:
/// w_i = exp(gain (l_i - max_j l_j)) / sum, gain = 1 / (ogain * N).
std::vector<double> normalizeLogWeights(const std::vector<double>& log_weights, double ogain);

/// Effective sample size 1 / sum w_i^2 of normalised weights (Grisetti et al. 2007, Eq. 20).
double effectiveSampleSize(const std::vector<double>& weights);

/// Low-variance (systematic) resampling: one uniform offset, N equally spaced pointers into
/// the cumulative weights. Returns for each new particle the index of the particle it copies.
/// The indices come out sorted; a particle of weight w is drawn floor(N w) or ceil(N w) times.
std::vector<std::size_t> systematicResample(const std::vector<double>& weights,
                                            std::mt19937_64& rng);

}  // namespace slam
}  // namespace aos
