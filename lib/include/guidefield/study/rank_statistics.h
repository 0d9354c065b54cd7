// guidefield — rank statistics for judging a predictor of error: ranks,
// Spearman's ρ and sparsification curves with their AUSE.
//
// Why ranks. A predictor Φ of image error E is useful for choosing views if
// it orders poses the way E does; its scale and any monotone distortion do
// not matter. Spearman's ρ measures that ordering globally; the
// sparsification curve (Ilg et al., "Uncertainty Estimates and Multi-
// Hypotheses Networks for Optical Flow", ECCV 2018) measures it where it
// matters most, at the worst samples: discard the samples Φ rates worst and
// see how fast the mean remaining error falls, against the oracle that
// discards by E itself. The area between the two (AUSE) is 0 exactly when Φ
// orders the samples as E does.
#pragma once

#include <optional>
#include <vector>

namespace gf {

// 1-based ranks of `values` in ascending order: the smallest gets 1, the
// largest values.size(). Equal values share the average of the ranks they
// span ("fractional" ranks), so {10, 20, 20, 5} → {2, 3.5, 3.5, 1} and the
// ranks always sum to n (n + 1) / 2. ±infinity ranks like any other value.
// An empty input gives an empty output. Throws InputError if a value is NaN
// (it has no place in the order).
std::vector<double> Ranks(const std::vector<double>& values);

// Spearman's rank correlation of paired samples: the Pearson correlation of
// Ranks(x) and Ranks(y), which with fractional ranks is the tie-corrected ρ.
// In [−1, 1]: 1 when y is a strictly increasing function of x, −1 when
// strictly decreasing. std::nullopt when there are fewer than 2 pairs or
// either input is constant (its ranks have no variance, ρ is undefined).
// Throws InputError if x.size() != y.size() or a value is NaN.
std::optional<double> SpearmanRho(const std::vector<double>& x, const std::vector<double>& y);

// A sparsification curve and its oracle, sampled at `steps` fractions.
struct SparsificationCurve {
  // k / steps for k = 0 .. steps − 1 (starts at 0, ends below 1).
  std::vector<double> fraction_removed;
  // Mean error of the samples kept after removing those with the largest
  // predictor, divided by the mean error of all samples (1 at fraction 0).
  std::vector<double> predicted;
  // The same, removing the samples with the largest error: the best any
  // predictor can do; never increases with the fraction, never above
  // `predicted` (up to rounding).
  std::vector<double> oracle;
  // Area under the sparsification error: the trapezoidal integral of
  // predicted − oracle over fraction_removed ∈ [0, (steps − 1) / steps].
  // ≥ 0 (up to rounding); 0 means the predictor removes the samples in the
  // oracle's order of error. Scale-free (both curves are relative to the
  // mean error), so comparable across data sets of different error units.
  double ause = 0.0;
};

// Sparsification of `error` (per sample, ≥ 0, e.g. an image error) by
// `predictor` (per sample, larger = predicted worse; any units). At fraction
// f = k / steps it removes m = min(round(f · n), n − 1) samples (round half
// up; at least one sample is always kept), taking those with the largest
// predictor first; among equal predictor values the sample with the larger
// index goes first, so the result is deterministic. The oracle removes by
// error with the same tie rule, so predictor == error gives ause == 0
// exactly. If every error is 0 all curve values (and ause) are 0.
// Throws InputError if the sizes differ, the input is empty, steps < 2, a
// predictor value is NaN, or an error value is negative or not finite.
SparsificationCurve Sparsification(const std::vector<double>& predictor, const std::vector<double>& error,
                                   int steps = 20);

}  // namespace gf
