//! Road profiles: the FFT evaluation equals the harmonic sum, the spectrum is ISO 8608's,
//! the tracks are uncorrelated, and every bad input is a typed error.

use covib_road::{RoadClass, RoadError, RoadSpec, RoadSpectrum, Track, welch};

#[test]
fn fft_sampling_equals_the_direct_double_loop() {
    // Small case, O(N·K) reference: heights and slopes at an arbitrary start x0.
    let road = RoadSpec::new(RoadClass::C, 60.0)
        .with_seed(5)
        .build()
        .unwrap();
    assert_eq!(
        road.component_count(),
        ((2.83f64 - 0.011) * 60.0).ceil() as usize
    );
    for (dx, x0, n) in [(0.05, 0.0, 1201), (0.0137, 1.2345, 900), (0.08, 17.0, 40)] {
        let mut s = road.sampler(dx, n).unwrap();
        let mut h = vec![0.0; n];
        let mut d = vec![0.0; n];
        for track in Track::BOTH {
            s.heights(track, x0, &mut h).unwrap();
            s.slopes(track, x0, &mut d).unwrap();
            let hmax = h.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            let dmax = d.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            for m in 0..n {
                let x = x0 + m as f64 * dx;
                let (he, de) = (road.height_direct(track, x), road.slope_direct(track, x));
                assert!(
                    (h[m] - he).abs() <= 1e-12 * hmax,
                    "height at x = {x}: {} vs {he}",
                    h[m]
                );
                assert!(
                    (d[m] - de).abs() <= 1e-12 * dmax,
                    "slope at x = {x}: {} vs {de}",
                    d[m]
                );
            }
        }
    }
}

#[test]
fn profile_covers_the_length_and_is_reproducible() {
    let spec = RoadSpec::new(RoadClass::B, 1000.0).with_seed(1);
    let p = spec.build().unwrap().profile(0.05).unwrap();
    assert_eq!(p.len(), 20001);
    assert!((p.x(p.len() - 1) - 1000.0).abs() < 1e-9);
    let q = spec.build().unwrap().profile(0.05).unwrap();
    assert_eq!(p, q);
    let r = spec.with_seed(2).build().unwrap().profile(0.05).unwrap();
    assert_ne!(p.left, r.left);
}

#[test]
fn component_variance_is_the_midpoint_rule_of_the_spectrum() {
    // Σ a_k²/2 = Σ G_d(n_k) Δn, the midpoint rule of ∫ G_d dn (closed form), which for
    // K = 2819 components of an n^-2 spectrum is within 0.1 %.
    let road = RoadSpec::new(RoadClass::D, 1000.0).build().unwrap();
    let var: f64 = road.amplitudes().iter().map(|a| a * a / 2.0).sum();
    let exact = road.spectrum().variance();
    assert!((var / exact - 1.0).abs() < 1e-3, "{var} vs {exact}");
}

#[test]
fn one_period_profile_has_exactly_the_variance_of_its_amplitudes() {
    // With L = 5000 m, K = ceil((2.83 − 0.011)·L) = 14 095 = 2.819 L, so Δn = 1/L, and
    // n_lo L = 55, so n_k L = 55 + k + ½. On the first N = L/dx = 62 500 samples (one
    // period of w²) every cross product cos(2π n_k x + φ_k) cos(2π n_l x + φ_l), k ≠ l,
    // and every cos² − ½ sums to zero exactly: their frequencies n_k ± n_l are whole
    // multiples of 1/L below the grid's 1/dx. The mean square is Σ a_k²/2 up to round-off
    // (seen 2e-14) for any phases. The reference is the closed form a_k² = 2 G_d(n_k) Δn,
    // G_d(n) = G_d(n0)(n/n0)^−2 (ISO 8608, class D: 1024e-6 m³, n0 = 0.1),
    // n_k = n_lo + (k + ½)Δn. Tolerance 1e-9 on σ²: a 10 % amplitude error (21 % on σ²)
    // fails by far.
    let (length, dx) = (5000.0, 0.08);
    let k = 14_095;
    let dn = (2.83 - 0.011) / k as f64;
    let gd = |n: f64| 1024e-6 * (n / 0.1f64).powi(-2);
    let amps: Vec<f64> = (0..k)
        .map(|i| (2.0 * gd(0.011 + (i as f64 + 0.5) * dn) * dn).sqrt())
        .collect();
    let var: f64 = amps.iter().map(|a| a * a / 2.0).sum();
    let mut worst: f64 = 0.0;
    for seed in 1..=6 {
        let road = RoadSpec::new(RoadClass::D, length)
            .with_seed(seed)
            .build()
            .unwrap();
        assert_eq!(road.component_count(), k);
        for (a, e) in road.amplitudes().iter().zip(&amps) {
            assert!((a / e - 1.0).abs() < 1e-14);
        }
        let p = road.profile(dx).unwrap();
        let n = 62_500;
        assert_eq!(p.len(), n + 1);
        for track in [&p.left, &p.right] {
            let ms = track[..n].iter().map(|w| w * w).sum::<f64>() / n as f64;
            let rel = ms / var - 1.0;
            worst = worst.max(rel.abs());
            assert!(rel.abs() < 1e-9, "seed {seed}: {ms} vs {var} ({rel:e})");
        }
    }
    eprintln!("one-period variance: largest relative error {worst:e}");
}

/// Mean of the Welch PSD of both tracks over octave bands, against the mean of `G_d`.
fn check_spectrum(spec: RoadSpec, tol: f64) {
    let dx = 0.05;
    let road = spec.build().unwrap();
    let p = road.profile(dx).unwrap();
    let nseg = 4096;
    let a = welch(&p.left, 1.0 / dx, nseg).unwrap();
    let b = welch(&p.right, 1.0 / dx, nseg).unwrap();
    let mut lo = 0.1;
    while lo < 2.0 {
        let hi = (lo * 2.0f64).min(2.4);
        let (mut est, mut gd, mut count) = (0.0, 0.0, 0);
        for (i, &n) in a.frequency.iter().enumerate() {
            if n >= lo && n < hi {
                est += 0.5 * (a.density[i] + b.density[i]);
                gd += spec.spectrum.g_d(n);
                count += 1;
            }
        }
        assert!(count >= 15);
        let ratio = est / gd;
        assert!(
            (ratio - 1.0).abs() < tol,
            "{spec:?}: band [{lo}, {hi}): ratio {ratio}"
        );
        lo = hi;
    }
}

#[test]
fn averaged_periodogram_matches_iso8608() {
    // 20 km, 4096-sample Hann segments (204.8 m, 50 % overlap, ~195 per track, both
    // tracks), octave bands of >= 20 bins from 0.1 to 2.4 cycles/m. The amplitudes are
    // deterministic (a_k² = 2 G_d Δn), so the usual χ² scatter of a periodogram is absent;
    // what remains is the interference of the ~24 components per bin with random phases,
    // averaged over ~390 periodograms and >= 20 bins: well under 1 % (seen: <= 0.6 %).
    // Tolerance 3 %.
    for (class, seed) in [(RoadClass::A, 11), (RoadClass::D, 12), (RoadClass::H, 13)] {
        check_spectrum(RoadSpec::new(class, 20_000.0).with_seed(seed), 0.03);
    }
    // The waviness exponent is honoured too.
    check_spectrum(
        RoadSpec::new(RoadClass::C, 20_000.0)
            .with_seed(14)
            .with_waviness(1.5),
        0.03,
    );
}

#[test]
fn tracks_are_uncorrelated_by_default() {
    // Over the full profile the components are (nearly) orthogonal, so the sample
    // correlation is ρ ≈ Σ a_k² cos(φL_k − φR_k) / Σ a_k² with independent uniform phase
    // differences: mean 0, standard deviation σ = sqrt(Σ a_k⁴ / 2) / Σ a_k². The bound is
    // 4σ (two-sided normal tail 6e-5).
    let road = RoadSpec::new(RoadClass::C, 20_000.0)
        .with_seed(3)
        .build()
        .unwrap();
    let p = road.profile(0.05).unwrap();
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>();
    let rho = dot(&p.left, &p.right) / (dot(&p.left, &p.left) * dot(&p.right, &p.right)).sqrt();
    let a2: f64 = road.amplitudes().iter().map(|a| a * a).sum();
    let a4: f64 = road.amplitudes().iter().map(|a| a.powi(4)).sum();
    let sigma = (a4 / 2.0).sqrt() / a2;
    assert!(sigma < 0.05, "{sigma}");
    assert!(rho.abs() < 4.0 * sigma, "ρ = {rho}, σ = {sigma}");
}

#[test]
fn bad_inputs_are_typed_errors() {
    let ok = RoadSpec::new(RoadClass::A, 100.0);
    for l in [0.0, -5.0, f64::NAN, f64::INFINITY] {
        let e = RoadSpec { length: l, ..ok }.build().unwrap_err();
        assert!(matches!(e, RoadError::InvalidLength { .. }), "{e}");
        assert!(e.to_string().contains("> 0"));
    }
    let e = ok.with_band(2.0, 1.0).build().unwrap_err();
    assert!(matches!(e, RoadError::InvalidBand { .. }), "{e}");
    let e = ok.with_band(0.0, 1.0).build().unwrap_err();
    assert!(matches!(e, RoadError::InvalidBand { .. }), "{e}");
    let e = ok.with_waviness(-1.0).build().unwrap_err();
    assert!(matches!(e, RoadError::InvalidWaviness { .. }), "{e}");
    let e = ok.with_components(0).build().unwrap_err();
    assert!(matches!(e, RoadError::InvalidComponents { .. }), "{e}");
    let e = RoadSpec::new(RoadClass::A, 1e12).build().unwrap_err();
    assert!(matches!(e, RoadError::InvalidComponents { .. }), "{e}");
    let road = ok.build().unwrap();
    for dx in [0.0, -0.1, f64::NAN] {
        let e = road.profile(dx).unwrap_err();
        assert!(matches!(e, RoadError::InvalidSpacing { .. }), "{e}");
    }
    // dx ≤ 1/(4 n_hi) = 0.0883 m for the default band.
    let e = road.profile(0.1).unwrap_err();
    match &e {
        RoadError::SpacingTooCoarse { dx, n_hi, limit } => {
            assert_eq!((*dx, *n_hi), (0.1, RoadSpectrum::DEFAULT_N_HI));
            assert!((limit - 1.0 / (4.0 * 2.83)).abs() < 1e-15);
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("1/(4·n_hi)"), "{e}");
    let e = RoadSpec::new(RoadClass::A, 1e7)
        .with_components(10)
        .build()
        .unwrap()
        .profile(1e-4)
        .unwrap_err();
    assert!(matches!(e, RoadError::TooManySamples { .. }), "{e}");
}
