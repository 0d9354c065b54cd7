// guidefield — the gradient methods a FieldStore can build, by name.
//
// The one registry of gradient methods: the store builds them
// (field_store.h), the study measures them (study/gradient_study.h), the
// command-line tool and JSON files name them by GradientMethodName.
#pragma once

#include <string>
#include <vector>

namespace gf {

enum class GradientMethod {
  kDirectFd,  // "direct-fd": central differences of ray-cast Φ (6 evaluations)
  kCachedFd,  // "cached-fd": the same through the FLANN cache of evaluated poses
  kRidders,   // "ridders": Ridders' extrapolated differences through the cache
  kLocal,     // "local": surrogate L, a quadratic fitted to cached neighbours' values and gradients
  kGlobal,    // "global": surrogate G, a multilevel cubic B-spline fitted to values and gradients
  kGrid,      // "grid": the paper's sampled grid (40 × 40 × 36), interpolated
  kAnalytic,        // "analytic": the exact gradient from the same cast (one evaluation)
  kCachedAnalytic,  // "cached-analytic": the same through a FLANN cache that keeps ∇Φ
};

// Every method, in the order above.
const std::vector<GradientMethod>& AllGradientMethods();

// The method's name: "direct-fd", "cached-fd", "ridders", "local", "global",
// "grid", "analytic", "cached-analytic".
const char* GradientMethodName(GradientMethod method);

// The method called `name`; throws InputError "gradient method 'NAME' is
// unknown (known: direct-fd, ...)" otherwise.
GradientMethod ParseGradientMethod(const std::string& name);

// True for the methods that answer through a cache (cached-fd, ridders,
// local, cached-analytic): they can be given a private cache
// (FieldStore::MakePrivateGradientSource).
bool UsesCache(GradientMethod method);

}  // namespace gf
