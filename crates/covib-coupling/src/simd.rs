//! Run-time selection of the fast path's instruction set.
//!
//! The kernels of the fast path ([`crate::schur`], [`crate::bartels_stewart`],
//! [`crate::dense`], [`crate::symmetric`]) write every multiply-add as `f64::mul_add`, a
//! fused operation with one rounding, and are inlined into each caller. An entry point
//! compiles them twice: once for the target's baseline and once with AVX2 and FMA enabled,
//! and [`has_avx2_fma`] picks the second on CPUs that have them (x86-64 since 2013).
//! Both compile the same operations in the same order, so the results are the same to the
//! bit: on a CPU without FMA, `mul_add` is the C library's correctly rounded `fma`, only
//! slower (about ten times, for the fast path). Elsewhere (aarch64, ...) `mul_add` is a
//! native instruction.

/// Whether the CPU executes AVX2 and FMA instructions (x86-64 only; `false` elsewhere).
#[inline]
pub(crate) fn has_avx2_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}
