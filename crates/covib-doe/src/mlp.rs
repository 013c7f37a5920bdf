//! Two-layer perceptron `n_in − n_hidden − n_out`: tanh hidden layer (MATLAB `tansig`),
//! linear output layer (`purelin`), Nguyen-Widrow initial weights (`initnw`).

use crate::error::{DoeError, Result, check_finite};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Weights and biases of an `n_in − n_hidden − n_out` network, flat:
/// `W1` (`n_hidden × n_in`, row-major), `b1` (`n_hidden`), `W2` (`n_out × n_hidden`,
/// row-major), `b2` (`n_out`); `n_hidden (n_in + 1) + n_out (n_hidden + 1)` values
/// (52 for 2-10-2). The network is
/// `a = tanh(W1 x + b1)`, `y = W2 a + b2`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mlp {
    n_in: usize,
    n_hidden: usize,
    n_out: usize,
    weights: Vec<f64>,
}

/// Number of weights and biases of an `n_in − n_hidden − n_out` network.
pub fn n_weights(n_in: usize, n_hidden: usize, n_out: usize) -> usize {
    n_hidden * (n_in + 1) + n_out * (n_hidden + 1)
}

fn check_sizes(n_in: usize, n_hidden: usize, n_out: usize) -> Result<()> {
    for (what, v) in [
        ("number of inputs", n_in),
        ("number of hidden neurons", n_hidden),
        ("number of outputs", n_out),
    ] {
        if v == 0 {
            return Err(DoeError::ZeroSize { what });
        }
    }
    Ok(())
}

impl Mlp {
    /// A network with the given flat weights (layout in the type docs).
    pub fn new(n_in: usize, n_hidden: usize, n_out: usize, weights: Vec<f64>) -> Result<Self> {
        check_sizes(n_in, n_hidden, n_out)?;
        let nw = n_weights(n_in, n_hidden, n_out);
        if weights.len() != nw {
            return Err(DoeError::SizeMismatch {
                what: "number of weights, n_hidden (n_in + 1) + n_out (n_hidden + 1)",
                expected: nw,
                got: weights.len(),
            });
        }
        check_finite("weights", &weights)?;
        Ok(Self {
            n_in,
            n_hidden,
            n_out,
            weights,
        })
    }

    /// Nguyen-Widrow initial weights for inputs already scaled to `[-1, 1]`, seeded
    /// (ChaCha8), following MATLAB's `initnw`:
    ///
    /// * hidden layer (`tansig`, active input range `[-2, 2]`): with `s = n_hidden`,
    ///   `r = n_in`, `w_mag = 0.7 s^{1/r}`, the rows of `W1` are random directions
    ///   (`rands` rows, uniform in `[-1, 1]`, normalised to unit length) times `w_mag`,
    ///   `b1 = w_mag · linspace(−1, 1, s) · sign(W1[:, 0])` (`b1 = 0` if `s = 1`);
    ///   both are then scaled by 2, the half-width of the active range;
    /// * output layer (`purelin`, infinite active range, for which `initnw` falls back
    ///   to `rands`): `W2`, `b2` uniform in `[-1, 1]`.
    ///
    /// Draw order: `W1` row by row, then `W2` row-major, then `b2`.
    pub fn nguyen_widrow(n_in: usize, n_hidden: usize, n_out: usize, seed: u64) -> Result<Self> {
        check_sizes(n_in, n_hidden, n_out)?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut w = vec![0.0; n_weights(n_in, n_hidden, n_out)];
        let (s, r) = (n_hidden, n_in);
        let w_mag = 0.7 * (s as f64).powf(1.0 / r as f64);
        const ACTIVE_HALF_WIDTH: f64 = 2.0; // tansig active range [-2, 2]
        for h in 0..s {
            let row = &mut w[h * r..(h + 1) * r];
            loop {
                for v in row.iter_mut() {
                    *v = rng.random_range(-1.0..=1.0);
                }
                let norm = row.iter().map(|v| v * v).sum::<f64>().sqrt();
                if norm > 0.0 {
                    row.iter_mut()
                        .for_each(|v| *v *= w_mag / norm * ACTIVE_HALF_WIDTH);
                    break;
                }
            }
        }
        for h in 0..s {
            let lin = if s == 1 {
                0.0
            } else {
                -1.0 + 2.0 * h as f64 / (s - 1) as f64
            };
            let sign = w[h * r].signum() * f64::from(w[h * r] != 0.0);
            w[s * r + h] = ACTIVE_HALF_WIDTH * w_mag * lin * sign;
        }
        for v in w[s * (r + 1)..].iter_mut() {
            *v = rng.random_range(-1.0..=1.0);
        }
        Ok(Self {
            n_in,
            n_hidden,
            n_out,
            weights: w,
        })
    }

    /// Number of inputs.
    pub fn n_in(&self) -> usize {
        self.n_in
    }

    /// Number of hidden neurons.
    pub fn n_hidden(&self) -> usize {
        self.n_hidden
    }

    /// Number of outputs.
    pub fn n_out(&self) -> usize {
        self.n_out
    }

    /// The flat weights.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    pub(crate) fn weights_mut(&mut self) -> &mut [f64] {
        &mut self.weights
    }

    /// Outputs for one (scaled) input.
    pub fn eval(&self, x: &[f64]) -> Result<Vec<f64>> {
        if x.len() != self.n_in {
            return Err(DoeError::SizeMismatch {
                what: "length of the network input",
                expected: self.n_in,
                got: x.len(),
            });
        }
        check_finite("x", x)?;
        let mut a = vec![0.0; self.n_hidden];
        let mut y = vec![0.0; self.n_out];
        forward(self.dims(), &self.weights, x, &mut a, &mut y);
        Ok(y)
    }

    pub(crate) fn dims(&self) -> Dims {
        Dims {
            n_in: self.n_in,
            n_hidden: self.n_hidden,
            n_out: self.n_out,
        }
    }

    /// Error unless sizes and weights are consistent (for deserialized networks).
    pub(crate) fn check(&self) -> Result<()> {
        Self::new(self.n_in, self.n_hidden, self.n_out, self.weights.clone()).map(|_| ())
    }
}

/// Layer sizes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Dims {
    pub n_in: usize,
    pub n_hidden: usize,
    pub n_out: usize,
}

/// MATLAB `tansig`: `2 / (1 + e^{−2z}) − 1`, mathematically `tanh z` (and cheaper
/// than `f64::tanh`); saturates to ±1 without overflow trouble (`e^{−2z} = ∞` gives −1).
#[inline]
pub fn tansig(z: f64) -> f64 {
    2.0 / (1.0 + (-2.0 * z).exp()) - 1.0
}

/// [`forward`] for consecutive samples: inputs `x` (`len × n_in`), hidden
/// activations into `a` (`len × n_hidden`), outputs into `y` (`len × n_out`), all
/// row-major. Bit-identical to [`forward`] sample by sample (same operation order).
pub(crate) fn forward_block(dm: Dims, w: &[f64], x: &[f64], a: &mut [f64], y: &mut [f64]) {
    let (ni, nh, no) = (dm.n_in, dm.n_hidden, dm.n_out);
    let (w1, rest) = w.split_at(nh * ni);
    let (b1, rest) = rest.split_at(nh);
    let (w2, b2) = rest.split_at(no * nh);
    for (xs, zs) in x.chunks_exact(ni).zip(a.chunks_exact_mut(nh)) {
        for ((z, &bh), wrow) in zs.iter_mut().zip(b1).zip(w1.chunks_exact(ni)) {
            let mut acc = bh;
            for (&wv, &xv) in wrow.iter().zip(xs) {
                acc += wv * xv;
            }
            *z = acc;
        }
    }
    for v in a.iter_mut() {
        *v = tansig(*v);
    }
    for (as_, ys) in a.chunks_exact(nh).zip(y.chunks_exact_mut(no)) {
        for ((yo, &bo), wrow) in ys.iter_mut().zip(b2).zip(w2.chunks_exact(nh)) {
            let mut acc = bo;
            for (&wv, &av) in wrow.iter().zip(as_) {
                acc += wv * av;
            }
            *yo = acc;
        }
    }
}

/// Forward pass with flat weights `w`: hidden activations into `a`, outputs into `y`.
#[inline]
pub(crate) fn forward(dm: Dims, w: &[f64], x: &[f64], a: &mut [f64], y: &mut [f64]) {
    let (ni, nh) = (dm.n_in, dm.n_hidden);
    let (w1, rest) = w.split_at(nh * ni);
    let (b1, rest) = rest.split_at(nh);
    let (w2, b2) = rest.split_at(dm.n_out * nh);
    // z = W1 x + b1, then a = tansig(z).
    for ((ah, &bh), wrow) in a.iter_mut().zip(b1).zip(w1.chunks_exact(ni)) {
        let mut z = bh;
        for (&wv, &xv) in wrow.iter().zip(x) {
            z += wv * xv;
        }
        *ah = tansig(z);
    }
    for ((yo, &bo), wrow) in y.iter_mut().zip(b2).zip(w2.chunks_exact(nh)) {
        let mut acc = bo;
        for (&wv, &av) in wrow.iter().zip(&*a) {
            acc += wv * av;
        }
        *yo = acc;
    }
}

/// Jacobian `∂y_k/∂w` of the outputs for one input, row-major `n_out × n_weights`,
/// into `jac`; `a` is scratch (hidden activations). Analytic:
/// `∂y_k/∂W1[h,i] = W2[k,h] (1 − a_h²) x_i`, `∂y_k/∂b1[h] = W2[k,h] (1 − a_h²)`,
/// `∂y_k/∂W2[k,h] = a_h`, `∂y_k/∂b2[k] = 1`, all others 0. Training uses the
/// structured form of `JᵀJ` in `trainlm`, checked against this in the tests.
#[cfg(test)]
pub(crate) fn output_jacobian(dm: Dims, w: &[f64], x: &[f64], a: &mut [f64], jac: &mut [f64]) {
    let (ni, nh, no) = (dm.n_in, dm.n_hidden, dm.n_out);
    let nw = n_weights(ni, nh, no);
    let mut y = vec![0.0; no];
    forward(dm, w, x, a, &mut y);
    let off_w2 = nh * (ni + 1);
    jac.fill(0.0);
    for k in 0..no {
        let row = &mut jac[k * nw..(k + 1) * nw];
        for h in 0..nh {
            let c = w[off_w2 + k * nh + h] * (1.0 - a[h] * a[h]);
            for i in 0..ni {
                row[h * ni + i] = c * x[i];
            }
            row[nh * ni + h] = c;
            row[off_w2 + k * nh + h] = a[h];
        }
        row[off_w2 + no * nh + k] = 1.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Analytic Jacobian equals central finite differences (step 1e-6, error
        /// O(h²) ≈ 1e-12 times third derivatives, plus round-off ≈ 1e-10).
        #[test]
        fn jacobian_matches_finite_differences(
            ni in 1usize..4, nh in 1usize..6, no in 1usize..4,
            seed: u64, xs in proptest::collection::vec(-1.5f64..1.5, 3),
            scale in 0.1f64..2.0,
        ) {
            let mut net = Mlp::nguyen_widrow(ni, nh, no, seed).unwrap();
            net.weights_mut().iter_mut().for_each(|v| *v *= scale);
            let dm = net.dims();
            let x = &xs[..ni];
            let nw = n_weights(ni, nh, no);
            let mut a = vec![0.0; nh];
            let mut jac = vec![0.0; no * nw];
            output_jacobian(dm, net.weights(), x, &mut a, &mut jac);
            let hstep = 1e-6;
            let (mut yp, mut ym) = (vec![0.0; no], vec![0.0; no]);
            for q in 0..nw {
                let mut w = net.weights().to_vec();
                w[q] += hstep;
                forward(dm, &w, x, &mut a, &mut yp);
                w[q] -= 2.0 * hstep;
                forward(dm, &w, x, &mut a, &mut ym);
                for k in 0..no {
                    let fd = (yp[k] - ym[k]) / (2.0 * hstep);
                    prop_assert!((fd - jac[k * nw + q]).abs() < 1e-7,
                        "k={} q={} fd={} an={}", k, q, fd, jac[k * nw + q]);
                }
            }
        }
    }

    #[test]
    fn nguyen_widrow_magnitudes() {
        // initnw: rows of W1 have norm 2·0.7·s^(1/r); |b1| = 2·w_mag·|linspace(−1, 1, s)|.
        let (r, s) = (2, 10);
        let net = Mlp::nguyen_widrow(r, s, 2, 42).unwrap();
        let w = net.weights();
        let w_mag = 2.0 * 0.7 * (s as f64).powf(0.5);
        for h in 0..s {
            let norm = (w[h * r].powi(2) + w[h * r + 1].powi(2)).sqrt();
            assert!((norm - w_mag).abs() < 1e-12);
            let lin = -1.0 + 2.0 * h as f64 / 9.0;
            assert!((w[s * r + h].abs() - w_mag * lin.abs()).abs() < 1e-12);
        }
        assert!(w[s * (r + 1)..].iter().all(|v| v.abs() <= 1.0));
        assert_eq!(w.len(), 52);
        assert_eq!(Mlp::nguyen_widrow(r, s, 2, 42).unwrap(), net);
    }

    #[test]
    fn tansig_is_tanh() {
        // Against the platform's tanh over [-24.4, 24.4].
        for k in -4000..=4000 {
            let z = k as f64 * 0.0061;
            let t: f64 = f64::tanh(z);
            assert!((tansig(z) - t).abs() <= 4.0 * f64::EPSILON, "{z}");
        }
        for z in [-800.0, -20.0, 20.0, 800.0, f64::MAX, f64::MIN] {
            assert_eq!(tansig(z), z.signum());
        }
    }

    #[test]
    fn block_forward_equals_per_sample_forward() {
        let net = Mlp::nguyen_widrow(3, 4, 2, 8).unwrap();
        let x: Vec<f64> = (0..15).map(|k| (k as f64 * 0.37).sin()).collect();
        let (mut a, mut y) = (vec![0.0; 20], vec![0.0; 10]);
        forward_block(net.dims(), net.weights(), &x, &mut a, &mut y);
        for s in 0..5 {
            let ys = net.eval(&x[3 * s..3 * s + 3]).unwrap();
            assert_eq!(ys[0].to_bits(), y[2 * s].to_bits());
            assert_eq!(ys[1].to_bits(), y[2 * s + 1].to_bits());
        }
    }

    #[test]
    fn forward_by_hand() {
        // 1-1-1: y = w2 tanh(w1 x + b1) + b2 with (w1, b1, w2, b2) = (2, −1, 3, 0.5).
        let net = Mlp::new(1, 1, 1, vec![2.0, -1.0, 3.0, 0.5]).unwrap();
        let y = net.eval(&[0.75]).unwrap();
        assert!((y[0] - (3.0 * 0.5f64.tanh() + 0.5)).abs() < 1e-14);
    }

    #[test]
    fn size_errors() {
        assert!(matches!(
            Mlp::new(0, 1, 1, vec![]),
            Err(DoeError::ZeroSize { .. })
        ));
        assert!(matches!(
            Mlp::nguyen_widrow(2, 0, 2, 0),
            Err(DoeError::ZeroSize {
                what: "number of hidden neurons"
            })
        ));
        assert!(matches!(
            Mlp::new(2, 10, 2, vec![0.0; 51]),
            Err(DoeError::SizeMismatch {
                expected: 52,
                got: 51,
                ..
            })
        ));
        assert!(matches!(
            Mlp::new(1, 1, 1, vec![0.0, f64::NAN, 0.0, 0.0]),
            Err(DoeError::NonFinite { index: 1, .. })
        ));
        let net = Mlp::new(1, 1, 1, vec![1.0; 4]).unwrap();
        assert!(matches!(
            net.eval(&[1.0, 2.0]),
            Err(DoeError::SizeMismatch { .. })
        ));
    }
}
