#pragma once
// Flushes denormals to zero for the lifetime of the guard (x86 SSE: FTZ and DAZ), and
// restores the caller's mode afterwards. Elsewhere a no-op: the detector keeps no
// recursive filter state, and its logs are floored, so denormals cannot accumulate.
#if defined(__SSE__) || defined(_M_X64)
#include <xmmintrin.h>
#endif

namespace vdrum::dsp {

class DenormalGuard {
 public:
#if defined(__SSE__) || defined(_M_X64)
  DenormalGuard() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }
  ~DenormalGuard() { _mm_setcsr(saved_); }

 private:
  unsigned saved_;
#else
  DenormalGuard() = default;
#endif
 public:
  DenormalGuard(const DenormalGuard&) = delete;
  DenormalGuard& operator=(const DenormalGuard&) = delete;
};

}  // namespace vdrum::dsp
