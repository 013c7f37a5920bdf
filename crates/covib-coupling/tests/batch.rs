//! `Analyzer::analyze_batch` against the single-design `Analyzer::analyze` (the same Smith
//! solver on one matrix at a time: the same `γ_i` and `λ_i` to the bit), against
//! `Analyzer::analyze_schur_into` (the Schur path) and covib-testkit's Kronecker-form solve
//! of eq 29 (`λ_i` within 1e-11 relative); a design's results independent of the rest of
//! its batch and of the order; designs the Smith solver hands back (undamped, unstable,
//! damped near the rule's limit) and designs that cannot be prepared get the verdict of
//! `analyze` and of the Schur path.

mod common;

use common::{KroneckerNorms, random_layout, truck, truck_with};
use covib_coupling::{Analyzer, Coefficients};
use covib_mount::Assembly;
use covib_testkit::systems::{body_chain, chain_names};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

type Outcome = Result<Coefficients, String>;

fn batch(asms: &[Assembly], basis: &str, sprung: &[&str]) -> Vec<Outcome> {
    let mut an = Analyzer::new();
    let mut out = Vec::new();
    an.analyze_batch(asms, basis, sprung, &mut out);
    out.into_iter()
        .map(|r| r.map_err(|e| e.to_string()))
        .collect()
}

fn single(asm: &Assembly, basis: &str, sprung: &[&str]) -> Outcome {
    Analyzer::new()
        .analyze(asm, basis, sprung)
        .map_err(|e| e.to_string())
}

fn schur(asm: &Assembly, basis: &str, sprung: &[&str]) -> Outcome {
    let mut out = Coefficients::default();
    Analyzer::new()
        .analyze_schur_into(asm, basis, sprung, &mut out)
        .map(|()| out)
        .map_err(|e| e.to_string())
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn assert_close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}");
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() <= tol * w.abs(), "{what}: {g} vs {w}");
    }
}

/// The relative tolerance on `λ`.
#[derive(Clone, Copy)]
enum Tol {
    Fixed(f64),
    /// The design's conditioning bound `εκ`, never below 1e-11 (needs the oracle).
    Conditioning,
}

/// Checks a batch against `analyze` (to the bit) and the Schur path, design by design, and
/// the first `oracle` designs against the Kronecker solve too (it costs `O(n⁶)`).
fn check_batch(asms: &[Assembly], basis: &str, sprung: &[&str], oracle: usize, tol: Tol) {
    let got = batch(asms, basis, sprung);
    assert_eq!(got.len(), asms.len());
    for (k, (asm, got)) in asms.iter().zip(&got).enumerate() {
        let kron = (k < oracle).then(|| KroneckerNorms::of(asm, basis, sprung));
        let tol = match (tol, &kron) {
            (Tol::Fixed(t), _) => t,
            (Tol::Conditioning, Some(kron)) => kron.conditioning_tolerance().max(1e-11),
            (Tol::Conditioning, None) => panic!("design {k}: the conditioning needs the oracle"),
        };
        let alone = single(asm, basis, sprung).unwrap();
        let got = got.as_ref().unwrap();
        assert_eq!(bits(&got.gamma), bits(&alone.gamma), "design {k}: γ");
        assert_eq!(bits(&got.lambda), bits(&alone.lambda), "design {k}: λ");
        let want = schur(asm, basis, sprung).unwrap();
        assert_eq!(bits(&got.gamma), bits(&want.gamma), "design {k}: γ");
        assert_close(
            &got.lambda,
            &want.lambda,
            tol,
            &format!("design {k}: λ vs Schur"),
        );
        if let Some(kron) = kron {
            assert_close(
                &got.lambda,
                &kron.lambda(),
                tol,
                &format!("design {k}: λ vs Kronecker"),
            );
        }
    }
}

#[test]
fn trucks_match_analyze_and_the_kronecker_solve() {
    // the symmetric truck splits into subsystems of 12 and 6 states; moving the front cab
    // mounts keeps the split, the damping scale changes the conditioning
    let asms: Vec<Assembly> = (0..9)
        .map(|k| truck_with(0.6 + 0.1 * k as f64, 0.5 + 0.25 * k as f64))
        .chain([truck()])
        .collect();
    check_batch(
        &asms,
        "chassis",
        &["cab", "carriage"],
        asms.len(),
        Tol::Fixed(1e-11),
    );
}

#[test]
fn body_chains_of_every_size_match() {
    // 12 to 36 states, nothing decoupled; five designs per size (one full batch of four
    // and a lone one); at 36 states one design against the oracle
    for bodies in [2usize, 3, 4, 6] {
        let (basis, sprung) = chain_names(bodies);
        let sprung: Vec<&str> = sprung.iter().map(String::as_str).collect();
        let asms: Vec<Assembly> = (0..5).map(|s| body_chain(bodies, 100 + s)).collect();
        check_batch(
            &asms,
            &basis,
            &sprung,
            if bodies < 6 { 5 } else { 1 },
            Tol::Fixed(1e-11),
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Random layouts of mixed body sizes, several per batch. Their damping ratios reach
    /// 10⁻³ and below, where the three solves (batch, Schur path, Kronecker) differ by up
    /// to 1.4·10⁻⁹ relative: at seed 12930388768563821996 (nb 1, sizes 2 and 3, six
    /// designs) design 4 has ζ_min = 1.2·10⁻³, `εκ` = 6·10⁻⁷, batch − Kronecker 3.9·10⁻¹⁰
    /// and Schur − Kronecker 1.0·10⁻⁹, so a fixed 1e-9 failed on the reference path's own
    /// error (proptest replays that case first, from `batch.proptest-regressions`). Hence
    /// the first-order bound `εκ` ([`KroneckerNorms::conditioning_tolerance`]), never below 1e-11
    /// (well-damped designs are held to that).
    #[test]
    fn random_layouts_match(seed in any::<u64>(), nb in 1usize..4, n1 in 1usize..4, n2 in 1usize..4, count in 1usize..7) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let asms: Vec<Assembly> = (0..count).map(|_| random_layout(&mut rng, nb, &[n1, n2])).collect();
        check_batch(&asms, "basis", &["s0", "s1"], asms.len(), Tol::Conditioning);
    }
}

/// A design's bits do not depend on its batch-mates nor on the order of the batch.
#[test]
fn results_do_not_depend_on_the_rest_of_the_batch() {
    let (basis, sprung) = chain_names(3);
    let sprung: Vec<&str> = sprung.iter().map(String::as_str).collect();
    let asms: Vec<Assembly> = (0..7).map(|s| body_chain(3, s)).collect();
    let all = batch(&asms, &basis, &sprung);
    let mut reversed: Vec<Assembly> = asms.clone();
    reversed.reverse();
    let rev = batch(&reversed, &basis, &sprung);
    for (k, asm) in asms.iter().enumerate() {
        let alone = batch(std::slice::from_ref(asm), &basis, &sprung);
        let bits = |o: &Outcome| {
            let c = o.as_ref().unwrap();
            c.gamma
                .iter()
                .chain(&c.lambda)
                .map(|v| v.to_bits())
                .collect::<Vec<u64>>()
        };
        assert_eq!(bits(&all[k]), bits(&alone[0]), "design {k} alone");
        assert_eq!(
            bits(&all[k]),
            bits(&rev[asms.len() - 1 - k]),
            "design {k} reversed"
        );
    }
    // a reused analyzer and output vector give the same bits
    let mut an = Analyzer::new();
    let mut out = Vec::new();
    an.analyze_batch(&asms[..3], &basis, &sprung, &mut out);
    an.analyze_batch(&asms, &basis, &sprung, &mut out);
    for (k, o) in out.iter().enumerate() {
        let o = o.as_ref().unwrap();
        let c = all[k].as_ref().unwrap();
        assert_eq!(o.lambda, c.lambda, "reused, design {k}");
    }
}

/// Designs the Smith solver must hand back get the Schur path's verdict, alone and in a
/// batch: an undamped truck (not asymptotically stable: an error), a truck damped near the
/// rule's limit, a design whose mass matrix is singular (it cannot be prepared), among good
/// designs.
#[test]
fn handed_back_and_failing_designs_get_the_verdict_of_analyze() {
    let mut singular = truck();
    singular.m[(4, 4)] = 0.0;
    let asms = vec![
        truck(),
        truck_with(0.977, 0.0),
        truck_with(0.977, 1e-7),
        singular,
        truck_with(0.8, 1.0),
        truck_with(0.977, -1.0),
    ];
    let sprung = ["cab", "carriage"];
    let got = batch(&asms, "chassis", &sprung);
    for (k, (asm, got)) in asms.iter().zip(&got).enumerate() {
        let alone = single(asm, "chassis", &sprung);
        match (schur(asm, "chassis", &sprung), got) {
            (Err(want), Err(got)) => {
                assert_eq!(got, &want, "design {k}");
                assert_eq!(alone.as_ref().unwrap_err(), &want, "design {k}");
            }
            (Ok(want), Ok(got)) => {
                assert_eq!(got.gamma, want.gamma, "design {k}");
                assert_close(&got.lambda, &want.lambda, 1e-11, &format!("design {k}"));
                assert_eq!(
                    bits(&got.lambda),
                    bits(&alone.unwrap().lambda),
                    "design {k}"
                );
            }
            (want, got) => panic!("design {k}: batch {got:?}, Schur path {want:?}"),
        }
    }
    assert!(got[1].is_err() && got[3].is_err() && got[5].is_err());
    assert!(got[0].is_ok() && got[4].is_ok());
}

/// An empty batch gives an empty output; the output shrinks to the batch.
#[test]
fn output_has_the_length_of_the_batch() {
    let mut an = Analyzer::new();
    let mut out = vec![Ok(Coefficients::default()); 3];
    an.analyze_batch(&[], "chassis", &["cab", "carriage"], &mut out);
    assert!(out.is_empty());
    an.analyze_batch(&[truck()], "chassis", &["cab", "carriage"], &mut out);
    assert_eq!(out.len(), 1);
}
