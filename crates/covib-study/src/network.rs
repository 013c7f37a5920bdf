//! The network from every `γ` to every `λ` (paper §4.3, §4.8: a 2-10-2 BPNN for the truck).

use covib_doe::{BpnnConfig, Split, TrainedNet, train_bpnn};

use crate::error::Result;
use crate::sample::StudySamples;

/// Trains the BPNN `(γ_1, …, γ_n) → (λ_1, …, λ_n)` with 10 hidden neurons and the
/// docs/MODEL.md §5 split: 10 % test, and 15 % of the rest for validation.
///
/// # Errors
/// As `covib_doe::train_bpnn`.
pub fn attenuation_network(s: &StudySamples, seed: u64) -> Result<TrainedNet> {
    let n = s.subsystems();
    let mut x = Vec::with_capacity(n * s.len());
    let mut t = Vec::with_capacity(n * s.len());
    for r in s.y.chunks(2 * n) {
        x.extend(&r[..n]);
        t.extend(&r[n..]);
    }
    let config = BpnnConfig {
        split: Split {
            test_fraction: 0.1,
            val_fraction: 0.15,
            seed,
        },
        init_seed: seed,
        ..BpnnConfig::default()
    };
    Ok(train_bpnn(&x, &t, n, n, &config)?)
}
