//! The recursive ISO 2631-1 `W_k` filter against the standard's analytic weighting
//! (steady-state sinusoids) and against the FFT weighting of a record (periodic steady
//! state); the streaming Welch accumulator against the batch estimate.

use covib_road::{RoadError, W_K, Welch, welch};
use num_complex::Complex64;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_1_SQRT_2, PI, TAU};

/// The steady-state gain of the digital `W_k` at `f` Hz: filter `sin(ωt)` for 40 s (the
/// slowest pole, the 0.4 Hz high pass, decays as e^{−1.78 t}: e^{−71}), then fit
/// `A sin + B cos` over the next 20 s by least squares (exact for a sinusoid).
fn steady_gain(fs: f64, f: f64) -> f64 {
    let mut filt = W_K.digital(fs).unwrap();
    let h = 1.0 / fs;
    let w = TAU * f;
    let (settle, meas) = ((40.0 * fs) as usize, (20.0 * fs) as usize);
    let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for n in 0..settle + meas {
        let (s, c) = (w * n as f64 * h).sin_cos();
        let y = filt.filter(s);
        if n >= settle {
            ss += s * s;
            sc += s * c;
            cc += c * c;
            ys += y * s;
            yc += y * c;
        }
    }
    let det = ss * cc - sc * sc;
    let a = (ys * cc - yc * sc) / det;
    let b = (yc * ss - ys * sc) / det;
    a.hypot(b)
}

/// ISO 2631-1:1997 Annex A's four sections of `W_k` (Table A.2 values), written out
/// here from the standard: band-limiting high pass and low pass (Butterworth, Q = 1/√2,
/// 0.4 and 100 Hz), a-v transition (12.5 Hz, Q4 = 0.63), upward step (2.37 and 3.35 Hz,
/// Q = 0.91), at `s = iω`.
fn sections(w: f64) -> [Complex64; 4] {
    let s = Complex64::new(0.0, w);
    let q = FRAC_1_SQRT_2;
    let (w1, w2, w4, w5, w6) = (TAU * 0.4, TAU * 100.0, TAU * 12.5, TAU * 2.37, TAU * 3.35);
    [
        s * s / (s * s + s * w1 / q + w1 * w1),
        w2 * w2 / (s * s + s * w2 / q + w2 * w2),
        (1.0 + s / w4) / (1.0 + s / (0.63 * w4) + s * s / (w4 * w4)),
        (s * s + s * w5 / 0.91 + w5 * w5) / (s * s + s * w6 / 0.91 + w6 * w6),
    ]
}

#[test]
fn steady_state_gain_is_the_analytic_wk_within_the_warping() {
    // The bilinear transform pre-warped at ω_w maps ω to the analog ω' = ω_w
    // tan(ωh/2)/tan(ω_w h/2), a relative frequency error ε ≈ ((ωh)² − (ω_w h)²)/12. A
    // section's log magnitude then moves by at most |slope| |ε|: the log-log slopes of
    // these sections are at most 2, and the low pass (corner 100 Hz, above the signal)
    // has slope 2 (f/f2)⁴ at most, so
    // |gain/|W_k| − 1| ≤ 4·(ω_m h)²/12 + 2 (f/f2)⁴ (ω2 h)²/12, ω_m = 2π max(f, 12.5 Hz).
    // Checked at 1 ms (the default step) and 0.25 ms.
    for fs in [1000.0, 4000.0] {
        let h = 1.0 / fs;
        for f in [0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 63.0] {
            let g = steady_gain(fs, f);
            let a = W_K.magnitude(f);
            let wm = TAU * f64::max(f, 12.5);
            let w2 = TAU * 100.0_f64.min(0.1 * fs);
            let tol = 4.0 * (wm * h).powi(2) / 12.0
                + 2.0 * (f / 100.0).powi(4) * (w2 * h).powi(2) / 12.0
                + 1e-6;
            let dev = g / a - 1.0;
            eprintln!(
                "fs {fs} Hz, f {f} Hz: gain {g:.6}, |W_k| {a:.6}, {dev:+.2e} (tol {tol:.1e})"
            );
            assert!(dev.abs() <= tol, "fs {fs}, f {f}: {g} vs {a}");
            // The deviation is the warping and nothing else: the product of the
            // standard's sections at each section's warped frequency (pre-warped at its
            // corner, the low pass at min(100 Hz, fs/10)).
            let warp = |fc: f64| {
                let wc = TAU * fc.min(0.1 * fs);
                wc * (PI * f * h).tan() / (0.5 * wc * h).tan()
            };
            let warped: f64 = [0.4, 100.0, 12.5, 3.35]
                .iter()
                .enumerate()
                .map(|(i, &fc)| sections(warp(fc))[i].norm())
                .product();
            assert!(
                (g / warped - 1.0).abs() < 1e-6,
                "fs {fs}, f {f}: {g} vs {warped}"
            );
        }
    }
    // The standard's sections are the crate's analytic W_k.
    for f in [0.3, 3.0, 30.0] {
        let p: Complex64 = sections(TAU * f).iter().product();
        assert!((p - W_K.response(f)).norm() < 1e-12);
    }
}

#[test]
fn periodic_steady_state_equals_the_fft_weighting() {
    // A random multisine on the FFT grid of a 65.5 s record at 1 kHz, 0.5-30 Hz: the
    // frequency-domain weighting of the record (circular over it) is the periodic steady
    // state of the analog filter. Filtering the record three times over and keeping the
    // last pass gives the digital filter's periodic steady state (the first two passes'
    // transient is e^{−1.78·131}). The two differ by the warping alone: at most 4·(ωh)²/12
    // = 1.2e-2 at 30 Hz, much less where the power is (seen: 3e-4).
    let fs = 1000.0;
    let n = 1 << 16;
    let df = fs / n as f64;
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let comps: Vec<(f64, f64, f64)> = (0..60)
        .map(|_| {
            let k = rng.random_range((0.5 / df) as usize..(30.0 / df) as usize);
            (
                k as f64 * df,
                rng.random::<f64>(),
                rng.random::<f64>() * TAU,
            )
        })
        .collect();
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            comps
                .iter()
                .map(|(f, a, p)| a * (TAU * f * t + p).cos())
                .sum()
        })
        .collect();
    let fft = W_K.weighted_rms(&x, fs).unwrap();
    let mut filt = W_K.digital(fs).unwrap();
    let mut sum = 0.0;
    for pass in 0..3 {
        for &xi in &x {
            let y = filt.filter(xi);
            if pass == 2 {
                sum += y * y;
            }
        }
    }
    let iir = (sum / n as f64).sqrt();
    let rel = iir / fft - 1.0;
    eprintln!("periodic steady state vs FFT weighting: {rel:e}");
    assert!(rel.abs() < 2e-3, "{iir} vs {fft}");
    // And exactly the digital filter's own frequency response on the same components
    // (the recursion against the response formula, no warping in between).
    // Components may share a bin: sum them as phasors per bin.
    let mut bins = std::collections::BTreeMap::<usize, Complex64>::new();
    for (f, a, p) in &comps {
        *bins.entry((f / df).round() as usize).or_default() += Complex64::from_polar(*a, *p);
    }
    let exact: f64 = bins
        .iter()
        .map(|(k, z)| 0.5 * (z * filt.response(*k as f64 * df)).norm_sqr())
        .sum();
    assert!(
        (iir / exact.sqrt() - 1.0).abs() < 1e-9,
        "{iir} vs {}",
        exact.sqrt()
    );
}

#[test]
fn bad_sampling_rates_are_errors() {
    for fs in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            W_K.digital(fs),
            Err(RoadError::InvalidSampleRate { .. })
        ));
    }
    // A low rate still gives a stable filter (sections pre-warped at fs/10).
    let mut f = W_K.digital(30.0).unwrap();
    let mut peak: f64 = 0.0;
    for n in 0..30_000 {
        peak = peak.max(f.filter(if n == 0 { 1.0 } else { 0.0 }).abs());
    }
    assert!(f.filter(0.0).abs() < 1e-12 * peak);
}

#[test]
fn welch_accumulator_needs_one_segment() {
    let mut w = Welch::new(100.0, 64).unwrap();
    for i in 0..63 {
        w.push(i as f64);
    }
    assert!(matches!(w.psd(), Err(RoadError::SignalTooShort { .. })));
    w.push(1.0);
    assert_eq!(w.segments(), 1);
    assert!(w.psd().is_ok());
    for nseg in [0, 6, 9] {
        assert!(Welch::new(100.0, nseg).is_err());
    }
    assert!(matches!(
        Welch::new(0.0, 64),
        Err(RoadError::InvalidSampleRate { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]
    /// Pushed sample by sample, the accumulator gives the batch `welch()` of the same
    /// samples to the bit, for any length (trailing partial segments included) and
    /// segment length.
    #[test]
    fn welch_accumulator_is_the_batch_estimate(
        seed in 0u64..1000,
        len in 8usize..6000,
        nseg_pow in 3u32..10,
    ) {
        let nseg = 1usize << nseg_pow;
        prop_assume!(len >= nseg);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let x: Vec<f64> = (0..len).map(|_| rng.random::<f64>() - 0.3).collect();
        let mut w = Welch::new(250.0, nseg).unwrap();
        for &xi in &x {
            w.push(xi);
        }
        prop_assert_eq!(w.samples(), len);
        prop_assert_eq!(w.segments(), (len - nseg) / (nseg / 2) + 1);
        prop_assert_eq!(w.psd().unwrap(), welch(&x, 250.0, nseg).unwrap());
    }
}
