// Internal: which instruction set the quality kernel uses. Chosen once from
// the processor (AVX-512, else AVX2 + FMA, else scalar); tests force each
// path in turn to check them all against the reference.
#pragma once

namespace gf::detail {

enum class KernelIsa { kAuto, kScalar, kAvx2, kAvx512 };

// The path the kernel takes now (never kAuto).
KernelIsa ActiveKernelIsa();
const char* KernelIsaName(KernelIsa isa);
// True if this processor can run `isa`.
bool KernelIsaSupported(KernelIsa isa);
// For tests and benchmarks: force a path (kAuto restores the default).
// Returns false, changing nothing, if the processor lacks it.
bool ForceKernelIsa(KernelIsa isa);

}  // namespace gf::detail
