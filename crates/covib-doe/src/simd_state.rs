//! Clearing the upper halves of the vector registers after faer.
//!
//! faer's matrix kernels (through the `gemm` crate) run AVX-512 code selected at run time
//! and can return with the upper halves of the `zmm` registers still marked in use. The
//! plain SSE code that runs next on the same thread, ours and libm's `exp` alike, then pays
//! a state-transition penalty: measured on this project's machine, `exp` went from 4 ns to
//! 142 ns per call after one faer product, which made the network's training (its forward
//! passes are mostly `exp`) about ten times slower. `vzeroupper` after each faer call
//! restores full speed; every faer kernel call goes through `faer_kernels.rs`, which
//! issues it. It changes no value: it only zeroes register halves that hold
//! nothing live between statements.

/// Executes `vzeroupper` if the CPU has AVX (a no-op elsewhere).
#[inline]
pub(crate) fn clear_upper_state() {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU supports AVX (checked just above), which is all that
            // `vzeroupper` requires.
            unsafe { zero_upper() }
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn zero_upper() {
    std::arch::x86_64::_mm256_zeroupper();
}
