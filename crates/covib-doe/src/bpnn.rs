//! The BPNN surrogate put together: the seeded split into training, validation and test
//! samples, `mapminmax` scaling, Nguyen-Widrow initial weights, Levenberg-Marquardt
//! training with early stopping (`trainlm.rs`), the test error, and JSON.

use crate::error::{DoeError, Result, check_finite};
use crate::mapminmax::MinMax;
use crate::mlp::{Mlp, n_weights};
use crate::split;
use crate::trainlm::{Data, LmParams, TrainReport, train_lm};
use serde::{Deserialize, Serialize};

/// Seeded division of the samples (docs/MODEL.md §5, choice: 10 000 samples → 1000 test,
/// and of the other 9000, 15 % = 1350 validation and 7650 training).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Split {
    /// Fraction of all samples kept out of training as the test set, in `[0, 1)`.
    pub test_fraction: f64,
    /// Fraction of the remaining samples used as validation set for early stopping,
    /// in `[0, 1)` (0: no early stopping).
    pub val_fraction: f64,
    /// Seed of the ChaCha8 permutation assigning samples to the sets.
    pub seed: u64,
}

impl Default for Split {
    fn default() -> Self {
        Self {
            test_fraction: 0.1,
            val_fraction: 0.15,
            seed: 0,
        }
    }
}

/// The samples of each set of a [`Split`] of `n` samples.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitIndices {
    /// Training samples.
    pub train: Vec<usize>,
    /// Validation samples (early stopping).
    pub val: Vec<usize>,
    /// Test samples, never seen in training.
    pub test: Vec<usize>,
}

impl Split {
    /// Which of `n` samples go to which set: a seeded ChaCha8 permutation of `0..n`
    /// whose first `round(test_fraction · n)` entries are the test set, the next
    /// `round(val_fraction · (n − n_test))` the validation set and the rest the training
    /// set, each in permutation order (the order training sees them in). Fractions
    /// outside `[0, 1)` are rejected by [`train_bpnn`]; here they are clamped.
    pub fn indices(&self, n: usize) -> SplitIndices {
        let perm = split::permutation(n, self.seed);
        let n_test = split::count(self.test_fraction.clamp(0.0, 1.0), n);
        let n_val = split::count(self.val_fraction.clamp(0.0, 1.0), n - n_test);
        let (test, rest) = perm.split_at(n_test);
        let (val, train) = rest.split_at(n_val);
        SplitIndices {
            train: train.to_vec(),
            val: val.to_vec(),
            test: test.to_vec(),
        }
    }
}

/// Configuration of [`train_bpnn`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BpnnConfig {
    /// Hidden neurons (10 in the paper).
    pub n_hidden: usize,
    /// Levenberg-Marquardt parameters.
    pub lm: LmParams,
    /// Division into training, validation and test samples.
    pub split: Split,
    /// Seed of the Nguyen-Widrow initial weights.
    pub init_seed: u64,
}

impl Default for BpnnConfig {
    fn default() -> Self {
        Self {
            n_hidden: 10,
            lm: LmParams::default(),
            split: Split::default(),
            init_seed: 0,
        }
    }
}

/// A trained network with its input/output scaling and test error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainedNet {
    net: Mlp,
    input_map: MinMax,
    output_map: MinMax,
    n_train: usize,
    n_val: usize,
    n_test: usize,
    split: Split,
    test_mse: Option<Vec<f64>>,
    report: TrainReport,
}

/// Trains an `n_in − n_hidden − n_out` BPNN on `n` samples: `x` row-major `n × n_in`,
/// `t` row-major `n × n_out` (`n = t.len() / n_out`), original units.
///
/// Steps (MATLAB `feedforwardnet` + `train` with `trainlm`): `mapminmax` settings from
/// all samples, as MATLAB configures the net with all data before dividing it;
/// seeded division by `config.split`; Nguyen-Widrow initial weights
/// (`config.init_seed`); Levenberg-Marquardt on the training set with early stopping
/// on the validation set; test MSE per output on the `[0, 1]` scale. Needs at least
/// as many training residuals as weights (`n_train · n_out ≥ n_weights`, a choice).
pub fn train_bpnn(
    x: &[f64],
    t: &[f64],
    n_in: usize,
    n_out: usize,
    config: &BpnnConfig,
) -> Result<TrainedNet> {
    // Size checks first (also rejects zero sizes).
    let nw = {
        Mlp::new(
            n_in,
            config.n_hidden,
            n_out,
            vec![0.0; n_weights(n_in, config.n_hidden, n_out)],
        )?;
        n_weights(n_in, config.n_hidden, n_out)
    };
    if !t.len().is_multiple_of(n_out) {
        return Err(DoeError::SizeMismatch {
            what: "length of t (a multiple of n_out)",
            expected: t.len() / n_out * n_out,
            got: t.len(),
        });
    }
    let n = t.len() / n_out;
    if x.len() != n * n_in {
        return Err(DoeError::SizeMismatch {
            what: "length of x (n_in per sample, as many samples as in t)",
            expected: n * n_in,
            got: x.len(),
        });
    }
    check_finite("x", x)?;
    check_finite("t", t)?;
    config.lm.check()?;
    for (name, v) in [
        ("test_fraction", config.split.test_fraction),
        ("val_fraction", config.split.val_fraction),
    ] {
        if !(v.is_finite() && (0.0..1.0).contains(&v)) {
            return Err(DoeError::InvalidParameter {
                name,
                value: v,
                allowed: "in [0, 1)",
            });
        }
    }
    let sets = config.split.indices(n);
    let (n_train, n_val, n_test) = (sets.train.len(), sets.val.len(), sets.test.len());
    if n_train * n_out < nw {
        return Err(DoeError::TooFewSamples {
            what: "BPNN training (training samples × outputs ≥ number of weights)",
            needed: nw.div_ceil(n_out),
            got: n_train,
        });
    }
    let input_map = MinMax::fit("input", x, n_in)?;
    let output_map = MinMax::fit("output", t, n_out)?;
    // Scaled copies of each set, in permutation order.
    let gather = |idx: &[usize]| {
        let mut xs = Vec::with_capacity(idx.len() * n_in);
        let mut ts = Vec::with_capacity(idx.len() * n_out);
        for &i in idx {
            let start = xs.len();
            xs.extend_from_slice(&x[i * n_in..(i + 1) * n_in]);
            input_map.apply(&mut xs[start..]);
            let start = ts.len();
            ts.extend_from_slice(&t[i * n_out..(i + 1) * n_out]);
            output_map.apply(&mut ts[start..]);
        }
        (xs, ts)
    };
    let (xtr, ttr) = gather(&sets.train);
    let (xva, tva) = gather(&sets.val);
    let train = Data {
        x: &xtr,
        t: &ttr,
        n: n_train,
    };
    let val = (n_val > 0).then_some(Data {
        x: &xva,
        t: &tva,
        n: n_val,
    });
    let mut net = Mlp::nguyen_widrow(n_in, config.n_hidden, n_out, config.init_seed)?;
    let report = train_lm(&mut net, train, val, &config.lm);
    let test_mse = (n_test > 0).then(|| {
        let (xte, tte) = gather(&sets.test);
        let mut sums = vec![0.0; n_out];
        for (xi, ti) in xte.chunks_exact(n_in).zip(tte.chunks_exact(n_out)) {
            // Inputs are finite and sizes checked, so eval cannot fail here.
            let y = net.eval(xi).unwrap_or_else(|_| vec![f64::NAN; n_out]);
            for o in 0..n_out {
                sums[o] += (y[o] - ti[o]).powi(2);
            }
        }
        // [-1, 1] → [0, 1] halves errors, so squared errors are quartered.
        sums.iter().map(|s| s / n_test as f64 / 4.0).collect()
    });
    Ok(TrainedNet {
        net,
        input_map,
        output_map,
        n_train,
        n_val,
        n_test,
        split: config.split,
        test_mse,
        report,
    })
}

impl TrainedNet {
    /// Prediction at `x` (length `n_in`) in original units.
    pub fn predict(&self, x: &[f64]) -> Result<Vec<f64>> {
        if x.len() != self.net.n_in() {
            return Err(DoeError::SizeMismatch {
                what: "length of the point to predict at",
                expected: self.net.n_in(),
                got: x.len(),
            });
        }
        let mut xs = x.to_vec();
        self.input_map.apply(&mut xs);
        let mut y = self.net.eval(&xs)?;
        self.output_map.reverse(&mut y);
        Ok(y)
    }

    /// The network (weights act on scaled data).
    pub fn net(&self) -> &Mlp {
        &self.net
    }

    /// Input scaling settings.
    pub fn input_map(&self) -> &MinMax {
        &self.input_map
    }

    /// Output scaling settings.
    pub fn output_map(&self) -> &MinMax {
        &self.output_map
    }

    /// Test-set MSE per output on the `[0, 1]` min-max scale (`None` without a test
    /// set).
    pub fn test_mse(&self) -> Option<&[f64]> {
        self.test_mse.as_deref()
    }

    /// Sizes of the training, validation and test sets.
    pub fn split_sizes(&self) -> (usize, usize, usize) {
        (self.n_train, self.n_val, self.n_test)
    }

    /// The division the net was trained with; `split().indices(n)` names the test
    /// samples of the `n` it was trained on, so its test error can be recomputed from
    /// the samples and [`TrainedNet::predict`].
    pub fn split(&self) -> &Split {
        &self.split
    }

    /// Training record.
    pub fn report(&self) -> &TrainReport {
        &self.report
    }

    /// JSON text of the whole trained net.
    pub fn to_json(&self) -> Result<String> {
        Ok(serde_json::to_string_pretty(self)?)
    }

    /// Reads a net written by [`TrainedNet::to_json`], checking its consistency.
    pub fn from_json(s: &str) -> Result<Self> {
        let net: Self = serde_json::from_str(s)?;
        net.net.check()?;
        net.input_map.check("input map", net.net.n_in())?;
        net.output_map.check("output map", net.net.n_out())?;
        Ok(net)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::StopReason;
    use crate::lhs::latin_hypercube;

    /// (sin x1 + x2², x1·x2) on [-2, 2] × [0, 1] from an LHS design.
    fn smooth_data(n: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
        let des = latin_hypercube(n, 2, seed).unwrap();
        let b = [
            crate::Interval::new(-2.0, 2.0).unwrap(),
            crate::Interval::new(0.0, 1.0).unwrap(),
        ];
        let x = des.map_to(&b).unwrap();
        let t = x
            .chunks_exact(2)
            .flat_map(|r| [r[0].sin() + r[1] * r[1], r[0] * r[1]])
            .collect();
        (x, t)
    }

    fn small_config() -> BpnnConfig {
        BpnnConfig {
            lm: LmParams {
                epochs: 200,
                ..Default::default()
            },
            split: Split {
                seed: 3,
                ..Default::default()
            },
            init_seed: 4,
            ..Default::default()
        }
    }

    #[test]
    fn fits_smooth_map_and_is_reproducible() {
        let (x, t) = smooth_data(600, 1);
        let cfg = small_config();
        let net = train_bpnn(&x, &t, 2, 2, &cfg).unwrap();
        assert_eq!(net.split_sizes(), (459, 81, 60));
        let mse = net.test_mse().unwrap();
        // Output ranges are ≈ 2.8 and 4; an MSE of 1e-5 on [0, 1] is an RMS error of
        // ≈ 0.3 % of the range.
        assert!(mse.iter().all(|&m| m < 1e-5), "test MSE {mse:?}");
        let y = net.predict(&[0.5, 0.5]).unwrap();
        assert!((y[0] - (0.5f64.sin() + 0.25)).abs() < 0.02, "{y:?}");
        assert!((y[1] - 0.25).abs() < 0.02, "{y:?}");
        let again = train_bpnn(&x, &t, 2, 2, &cfg).unwrap();
        let bits = |n: &TrainedNet| {
            n.net()
                .weights()
                .iter()
                .map(|w| w.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&net), bits(&again));
        let other = train_bpnn(
            &x,
            &t,
            2,
            2,
            &BpnnConfig {
                init_seed: 5,
                ..cfg
            },
        )
        .unwrap();
        assert_ne!(bits(&net), bits(&other));
    }

    /// Bit-identical weights with 1 and 3 threads (fixed chunks, ordered sums). 2500
    /// samples give several 1024-sample chunks.
    #[test]
    fn training_independent_of_thread_count() {
        let (x, t) = smooth_data(2500, 6);
        let cfg = BpnnConfig {
            lm: LmParams {
                epochs: 15,
                ..Default::default()
            },
            ..Default::default()
        };
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| train_bpnn(&x, &t, 2, 2, &cfg).unwrap())
        };
        let (a, b) = (run(1), run(3));
        let bits = |n: &TrainedNet| {
            n.net()
                .weights()
                .iter()
                .map(|w| w.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&a), bits(&b));
        assert_eq!(a.report(), b.report());
    }

    /// Written and read back, the net predicts the same bits everywhere; and its test
    /// MSE is recomputed from the samples alone: the test set from `split().indices`,
    /// predictions in original units, both scaled by the output map to `[-1, 1]`, the
    /// squared error quartered for the `[0, 1]` scale.
    #[test]
    fn json_round_trip_predicts_the_same_and_recomputes_the_test_error() {
        let (x, t) = smooth_data(400, 2);
        let cfg = BpnnConfig {
            lm: LmParams {
                epochs: 30,
                ..Default::default()
            },
            split: Split {
                seed: 9,
                ..Default::default()
            },
            ..Default::default()
        };
        let net = train_bpnn(&x, &t, 2, 2, &cfg).unwrap();
        let s = net.to_json().unwrap();
        let back = TrainedNet::from_json(&s).unwrap();
        assert_eq!(back, net);
        for k in 0..200 {
            let p = [-2.5 + 0.025 * k as f64, ((k * 37) % 101) as f64 / 100.0];
            let (a, b) = (net.predict(&p).unwrap(), back.predict(&p).unwrap());
            assert_eq!(a[0].to_bits(), b[0].to_bits());
            assert_eq!(a[1].to_bits(), b[1].to_bits());
        }
        let sets = back.split().indices(400);
        assert_eq!(sets.test.len(), 40);
        assert_eq!(
            (sets.train.len(), sets.val.len(), sets.test.len()),
            back.split_sizes()
        );
        let mut sums = [0.0; 2];
        for &i in &sets.test {
            let mut y = back.predict(&x[2 * i..2 * i + 2]).unwrap();
            let mut ti = [t[2 * i], t[2 * i + 1]];
            back.output_map().apply(&mut y);
            back.output_map().apply(&mut ti);
            for o in 0..2 {
                sums[o] += (y[o] - ti[o]).powi(2);
            }
        }
        let mse = back.test_mse().unwrap();
        for o in 0..2 {
            let again = sums[o] / 40.0 / 4.0;
            // Predicting through the output map and back rounds differently from the
            // scaled evaluation used in training: agreement to rounding.
            assert!(
                (again - mse[o]).abs() <= 1e-9 * mse[o],
                "{again} vs {}",
                mse[o]
            );
        }
        assert!(matches!(TrainedNet::from_json("{"), Err(DoeError::Json(_))));
        let mut v: serde_json::Value = serde_json::from_str(&s).unwrap();
        v["net"]["weights"].as_array_mut().unwrap().pop();
        assert!(matches!(
            TrainedNet::from_json(&v.to_string()),
            Err(DoeError::SizeMismatch { .. })
        ));
    }

    #[test]
    fn goal_and_epoch_limit_through_train_bpnn() {
        let (x, t) = smooth_data(300, 3);
        let loose = BpnnConfig {
            lm: LmParams {
                goal: 1e-2,
                ..Default::default()
            },
            ..Default::default()
        };
        let net = train_bpnn(&x, &t, 2, 2, &loose).unwrap();
        assert_eq!(net.report().stop, StopReason::Goal);
        // No validation set: the last weights are returned and no validation stop.
        let noval = BpnnConfig {
            lm: LmParams {
                epochs: 5,
                ..Default::default()
            },
            split: Split {
                val_fraction: 0.0,
                ..Default::default()
            },
            ..Default::default()
        };
        let net = train_bpnn(&x, &t, 2, 2, &noval).unwrap();
        assert_eq!(net.report().stop, StopReason::MaxEpochs);
        assert_eq!(net.report().epochs, 5);
        assert_eq!(net.report().best_epoch, 5);
        assert!(net.report().val_mse.is_none());
    }

    #[test]
    fn bad_input_is_an_error() {
        let (x, t) = smooth_data(100, 4);
        let cfg = BpnnConfig::default();
        assert!(matches!(
            train_bpnn(&x, &t[..199], 2, 2, &cfg),
            Err(DoeError::SizeMismatch { .. })
        ));
        assert!(matches!(
            train_bpnn(&x[..198], &t, 2, 2, &cfg),
            Err(DoeError::SizeMismatch {
                expected: 200,
                got: 198,
                ..
            })
        ));
        assert!(matches!(
            train_bpnn(&x, &t, 0, 2, &cfg),
            Err(DoeError::ZeroSize { .. })
        ));
        // 2-10-2 has 52 weights: 20 samples → 18 − 3 = 15 training samples, 30 < 52.
        assert!(matches!(
            train_bpnn(&x[..40], &t[..40], 2, 2, &cfg),
            Err(DoeError::TooFewSamples {
                needed: 26,
                got: 15,
                ..
            })
        ));
        let mut xb = x.clone();
        xb[5] = f64::NAN;
        assert!(matches!(
            train_bpnn(&xb, &t, 2, 2, &cfg),
            Err(DoeError::NonFinite {
                what: "x",
                index: 5,
                ..
            })
        ));
        let tc: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(i, &v)| if i % 2 == 1 { 3.0 } else { v })
            .collect();
        assert!(matches!(
            train_bpnn(&x, &tc, 2, 2, &cfg),
            Err(DoeError::ConstantColumn {
                what: "output",
                index: 1,
                ..
            })
        ));
        let bad = BpnnConfig {
            split: Split {
                test_fraction: 1.0,
                ..Default::default()
            },
            ..Default::default()
        };
        assert!(matches!(
            train_bpnn(&x, &t, 2, 2, &bad),
            Err(DoeError::InvalidParameter {
                name: "test_fraction",
                ..
            })
        ));
        let bad = BpnnConfig {
            lm: LmParams {
                mu: -1.0,
                ..Default::default()
            },
            ..Default::default()
        };
        assert!(matches!(
            train_bpnn(&x, &t, 2, 2, &bad),
            Err(DoeError::InvalidParameter { name: "mu", .. })
        ));
        let net = train_bpnn(
            &x,
            &t,
            2,
            2,
            &BpnnConfig {
                lm: LmParams {
                    epochs: 2,
                    ..Default::default()
                },
                ..cfg
            },
        )
        .unwrap();
        assert!(matches!(
            net.predict(&[1.0]),
            Err(DoeError::SizeMismatch { .. })
        ));
    }
}
