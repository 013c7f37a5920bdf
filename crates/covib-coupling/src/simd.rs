//! Run-time selection of the fast path's instruction set.
//!
//! The kernels of the fast path (the modules of [`crate::linalg`]) write the multiply-adds
//! of their inner loops as `f64::mul_add`, a fused operation with one rounding; their other
//! products and sums are plain operations, which the compiler never fuses (Rust does not
//! contract floating-point expressions). Each kernel is compiled twice, once for the
//! target's baseline and once with AVX2 and FMA enabled, and [`has_avx2_fma`] picks the
//! second on CPUs that have them (x86-64 since 2013). Both compile the same operations in
//! the same order, so the results are the same to the bit: on a CPU without FMA, `mul_add`
//! is the C library's correctly rounded `fma`, only slower (about ten times, for the fast
//! path). Elsewhere (aarch64, ...) `mul_add` is a native instruction and there is one
//! build.
//!
//! The kernels on one matrix in quads of rows ([`crate::linalg::quads`]) have a third
//! build, with AVX-512 F and VL as well ([`dispatch_wide`]): two adjacent quads are eight
//! contiguous rows, which the compiler then moves in one 512-bit register, doing each
//! entry's operations as before (the same bits; the tests compare the builds).

#[cfg(test)]
thread_local! {
    /// Test hook: when set, this thread runs the baseline build of every kernel.
    pub(crate) static FORCE_BASELINE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    /// Test hook: when set, this thread runs no AVX-512 build (the AVX2/FMA one instead).
    pub(crate) static FORCE_AVX2: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Whether the CPU executes AVX2 and FMA instructions (x86-64 only; `false` elsewhere,
/// where the dispatchers do not ask).
#[inline]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(crate) fn has_avx2_fma() -> bool {
    #[cfg(test)]
    if FORCE_BASELINE.with(|f| f.get()) {
        return false;
    }
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Whether the CPU executes AVX-512 F and VL instructions, and AVX2 and FMA ones
/// ([`has_avx2_fma`]); `false` off x86-64. Asked once per process (it is asked at every
/// call of a quad kernel).
#[inline]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(crate) fn has_avx512() -> bool {
    #[cfg(test)]
    if FORCE_AVX2.with(|f| f.get()) || FORCE_BASELINE.with(|f| f.get()) {
        return false;
    }
    #[cfg(target_arch = "x86_64")]
    {
        static AVX512: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        *AVX512.get_or_init(|| {
            has_avx2_fma()
                && std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512vl")
        })
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// As [`dispatch`], with a third build where [`has_avx512`] says so: the kernel `$wide`
/// compiled with AVX-512 F and VL too (for the quad kernels, whose adjacent quads fill a
/// 512-bit register; `$wide` may tile for its 32 registers, with the same operations per
/// entry as `$body`).
macro_rules! dispatch_wide {
    ($(#[$m:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? = $wide:ident, $body:ident;) => {
        $(#[$m])*
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            if crate::simd::has_avx512() {
                #[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
                #[inline(never)]
                fn avx512($($arg: $ty),*) $(-> $ret)? {
                    $wide($($arg),*)
                }
                // SAFETY: the CPU executes these instructions (checked just above).
                return unsafe { avx512($($arg),*) };
            }
            // the AVX2/FMA and baseline builds, as for every kernel
            crate::simd::dispatch! {
                fn narrow($($arg: $ty),*) $(-> $ret)? = $body;
            }
            narrow($($arg),*)
        }
    };
}
pub(crate) use dispatch_wide;

/// Defines `$name` as a dispatcher over the `#[inline(always)]` kernel `$body`: the
/// AVX2/FMA build where [`has_avx2_fma`] says so, the baseline build otherwise. Each build
/// is a function of its own (one per kernel keeps the optimizer's inlining decisions
/// local; a single build of the whole pipeline measured slower).
macro_rules! dispatch {
    ($(#[$m:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? = $body:ident;) => {
        $(#[$m])*
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            if crate::simd::has_avx2_fma() {
                #[target_feature(enable = "avx2,fma")]
                #[inline(never)]
                fn avx2_fma($($arg: $ty),*) $(-> $ret)? {
                    $body($($arg),*)
                }
                // SAFETY: the CPU executes AVX2 and FMA instructions (checked just above).
                return unsafe { avx2_fma($($arg),*) };
            }
            $body($($arg),*)
        }
    };
}
pub(crate) use dispatch;
