#include "guidefield/store/gradient_method.h"

#include "guidefield/core/error.h"
#include "internal/check.h"

namespace gf {

const std::vector<GradientMethod>& AllGradientMethods() {
  static const std::vector<GradientMethod> methods = {GradientMethod::kDirectFd, GradientMethod::kCachedFd,
                                                      GradientMethod::kRidders,  GradientMethod::kLocal,
                                                      GradientMethod::kGlobal,   GradientMethod::kGrid,
                                                      GradientMethod::kAnalytic, GradientMethod::kCachedAnalytic};
  return methods;
}

const char* GradientMethodName(GradientMethod method) {
  switch (method) {
    case GradientMethod::kDirectFd: return "direct-fd";
    case GradientMethod::kCachedFd: return "cached-fd";
    case GradientMethod::kRidders: return "ridders";
    case GradientMethod::kLocal: return "local";
    case GradientMethod::kGlobal: return "global";
    case GradientMethod::kGrid: return "grid";
    case GradientMethod::kAnalytic: return "analytic";
    case GradientMethod::kCachedAnalytic: return "cached-analytic";
  }
  GF_CHECK(false);
  return "";
}

GradientMethod ParseGradientMethod(const std::string& name) {
  std::string known;
  for (GradientMethod method : AllGradientMethods()) {
    if (name == GradientMethodName(method)) return method;
    known += (known.empty() ? "" : ", ") + std::string(GradientMethodName(method));
  }
  throw InputError("gradient method '" + name + "' is unknown (known: " + known + ")");
}

bool UsesCache(GradientMethod method) {
  return method == GradientMethod::kCachedFd || method == GradientMethod::kRidders || method == GradientMethod::kLocal ||
         method == GradientMethod::kCachedAnalytic;
}

}  // namespace gf
