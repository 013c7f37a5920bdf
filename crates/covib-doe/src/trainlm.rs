//! Levenberg-Marquardt training with MATLAB `trainlm` semantics.

use crate::error::{DoeError, Result};
use crate::mlp::{Dims, Mlp, forward_block, n_weights};
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Parameters of [`crate::train_bpnn`]'s Levenberg-Marquardt loop, defaults as
/// MATLAB `trainlm` except `goal` (the paper's 1e-8; `trainlm`'s own default is 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LmParams {
    /// Maximum number of epochs (`epochs`, 1000).
    pub epochs: usize,
    /// Stop when the training MSE is `≤ goal` (`goal`, 1e-8 here; `trainlm`: 0).
    pub goal: f64,
    /// Stop when the gradient norm `‖Jᵀe‖` is below this (`min_grad`, 1e-7).
    pub min_grad: f64,
    /// Initial damping `μ` (`mu`, 1e-3).
    pub mu: f64,
    /// Factor applied to `μ` after a successful step (`mu_dec`, 0.1).
    pub mu_dec: f64,
    /// Factor applied to `μ` after a failed step (`mu_inc`, 10).
    pub mu_inc: f64,
    /// Stop when `μ` exceeds this (`mu_max`, 1e10).
    pub mu_max: f64,
    /// Stop after this many consecutive validation failures (`max_fail`, 6).
    pub max_fail: usize,
}

impl Default for LmParams {
    fn default() -> Self {
        Self {
            epochs: 1000,
            goal: 1e-8,
            min_grad: 1e-7,
            mu: 1e-3,
            mu_dec: 0.1,
            mu_inc: 10.0,
            mu_max: 1e10,
            max_fail: 6,
        }
    }
}

impl LmParams {
    /// Error unless every parameter is in its allowed range (the checks of
    /// `trainlm.m`).
    pub fn check(&self) -> Result<()> {
        let bad = |name, value: f64, allowed| {
            Err(DoeError::InvalidParameter {
                name,
                value,
                allowed,
            })
        };
        if self.epochs == 0 {
            return bad("epochs", 0.0, "an integer ≥ 1");
        }
        if self.goal.is_nan() || self.goal < 0.0 {
            return bad("goal", self.goal, "≥ 0");
        }
        if self.min_grad.is_nan() || self.min_grad < 0.0 {
            return bad("min_grad", self.min_grad, "≥ 0");
        }
        if !(self.mu > 0.0 && self.mu.is_finite()) {
            return bad("mu", self.mu, "finite and > 0");
        }
        if !(self.mu_dec > 0.0 && self.mu_dec < 1.0) {
            return bad("mu_dec", self.mu_dec, "in (0, 1)");
        }
        if !(self.mu_inc > 1.0 && self.mu_inc.is_finite()) {
            return bad("mu_inc", self.mu_inc, "finite and > 1");
        }
        if !(self.mu_max >= self.mu && self.mu_max.is_finite()) {
            return bad("mu_max", self.mu_max, "finite and ≥ mu");
        }
        if self.max_fail == 0 {
            return bad("max_fail", 0.0, "an integer ≥ 1");
        }
        Ok(())
    }
}

/// Why training stopped (the `trainlm` stopping criteria, checked in this order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StopReason {
    /// Training MSE reached `goal`.
    Goal,
    /// `epochs` epochs done.
    MaxEpochs,
    /// Gradient norm below `min_grad`.
    MinGradient,
    /// `μ` exceeded `mu_max`.
    MuMax,
    /// `max_fail` consecutive epochs without a validation improvement.
    ValidationStop,
}

/// What the training did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainReport {
    /// Epochs run.
    pub epochs: usize,
    /// Why it stopped.
    pub stop: StopReason,
    /// Epoch of the returned weights (best validation MSE; the last epoch without
    /// a validation set).
    pub best_epoch: usize,
    /// Training MSE (scaled targets, all outputs) of the returned weights.
    pub train_mse: f64,
    /// Validation MSE of the returned weights (`None` without a validation set).
    pub val_mse: Option<f64>,
    /// Final gradient norm `‖Jᵀe‖`.
    pub gradient: f64,
    /// Final `μ`.
    pub mu: f64,
}

/// Row-major scaled inputs `x` (`n × n_in`) and targets `t` (`n × n_out`).
#[derive(Clone, Copy)]
pub(crate) struct Data<'a> {
    pub x: &'a [f64],
    pub t: &'a [f64],
    pub n: usize,
}

/// Samples per work item of the parallel loops. The chunks are fixed and their
/// partial sums are added in chunk order, so results are bit-identical whatever the
/// number of threads.
const CHUNK: usize = 1024;

/// Sum of squared errors over `data`; activations into `a` (`n × n_hidden`), errors
/// `e = t − y` into `e` (`n × n_out`).
fn sse(dm: Dims, w: &[f64], d: Data, a: &mut [f64], e: &mut [f64]) -> f64 {
    let (ni, nh, no) = (dm.n_in, dm.n_hidden, dm.n_out);
    let partial: Vec<f64> = a[..d.n * nh]
        .par_chunks_mut(CHUNK * nh)
        .zip(e[..d.n * no].par_chunks_mut(CHUNK * no))
        .enumerate()
        .map(|(c, (ac, ec))| {
            let len = ac.len() / nh;
            let k0 = c * CHUNK;
            let mut y = vec![0.0; len * no];
            forward_block(dm, w, &d.x[k0 * ni..(k0 + len) * ni], ac, &mut y);
            let mut s = 0.0;
            for ((ek, &yk), &tk) in ec.iter_mut().zip(&y).zip(&d.t[k0 * no..(k0 + len) * no]) {
                let err = tk - yk;
                *ek = err;
                s += err * err;
            }
            s
        })
        .collect();
    partial.iter().sum()
}

/// One chunk's share of `G = ΦᵀΦ` (`m × m`) and of `Jᵀe` (first layer, second layer).
fn gram_chunk(
    dm: Dims,
    w2: &[f64],
    d: Data,
    a: &[f64],
    e: &[f64],
    range: std::ops::Range<usize>,
) -> (faer::Mat<f64>, Vec<f64>, Vec<f64>) {
    let (ni, nh, no) = (dm.n_in, dm.n_hidden, dm.n_out);
    let (ri, na, nb) = (ni + 1, nh * (ni + 1), nh + 1);
    let m = na + nb;
    let mut je_a = vec![0.0; na];
    let mut je_b = vec![0.0; no * nb];
    // Φ (len × m, row-major): row j is φ of sample range.start + j.
    let mut phi = vec![0.0; range.len() * m];
    let mut r = vec![0.0; nh];
    for (row, k) in phi.chunks_exact_mut(m).zip(range.clone()) {
        let x = &d.x[k * ni..(k + 1) * ni];
        let a_k = &a[k * nh..(k + 1) * nh];
        let e_k = &e[k * no..(k + 1) * no];
        // r = W2ᵀ e (back-propagated error at the hidden layer, before tansig').
        r.fill(0.0);
        for (o, &eo) in e_k.iter().enumerate() {
            for (rh, &wv) in r.iter_mut().zip(&w2[o * nh..(o + 1) * nh]) {
                *rh += wv * eo;
            }
        }
        let (pa, pb) = row.split_at_mut(na);
        for (h, ((blk, &ah), &rh)) in pa.chunks_exact_mut(ri).zip(a_k).zip(&r).enumerate() {
            let gh = 1.0 - ah * ah;
            for (b, &xi) in blk[..ni].iter_mut().zip(x) {
                *b = gh * xi;
            }
            blk[ni] = gh;
            for (ja, &b) in je_a[h * ri..(h + 1) * ri].iter_mut().zip(&*blk) {
                *ja += b * rh;
            }
        }
        pb[..nh].copy_from_slice(a_k);
        pb[nh] = 1.0;
        for (o, &eo) in e_k.iter().enumerate() {
            for (jb, &b) in je_b[o * nb..(o + 1) * nb].iter_mut().zip(&*pb) {
                *jb += b * eo;
            }
        }
    }
    let phi = faer::MatRef::from_row_major_slice(&phi, range.len(), m);
    let mut g = faer::Mat::<f64>::zeros(m, m);
    // Sequential product inside the chunk (bit-reproducible).
    crate::faer_kernels::matmul(g.as_mut(), faer::Accum::Replace, phi.transpose(), phi);
    (g, je_a, je_b)
}

/// Gauss-Newton normal matrix `JᵀJ` and `Jᵀe` for `J = ∂y/∂w` over all samples and
/// outputs, from the activations `a` and errors `e` of the current weights.
///
/// Uses the structure of `J` instead of forming it: with `φ = (g_h x̃_i; ã)`,
/// `g = 1 − a²`, `x̃ = (x, 1)`, `ã = (a, 1)` and `G = Σ_samples φ φᵀ`,
/// `JᵀJ[(h,i),(h',i')] = (W2ᵀW2)_{hh'} G`, `JᵀJ[(h,i),(k,h'')] = W2[k,h] G`,
/// `JᵀJ[(k,h),(k',h')] = δ_{kk'} G`; `G` is a sum of `m × CHUNK` by `CHUNK × m`
/// products (`m = n_hidden (n_in + 2) + 1`, 41 for 2-10-2) instead of `n_out · n`
/// rank-one updates of size `n_weights²`. Returns `‖Jᵀe‖`.
pub(crate) fn normal_equations(
    dm: Dims,
    w: &[f64],
    d: Data,
    a: &[f64],
    e: &[f64],
    jj: &mut DMatrix<f64>,
    je: &mut DVector<f64>,
) -> f64 {
    let (ni, nh, no) = (dm.n_in, dm.n_hidden, dm.n_out);
    let (ri, na, nb) = (ni + 1, nh * (ni + 1), nh + 1);
    let off_w2 = nh * ri;
    let w2 = &w[off_w2..off_w2 + no * nh];
    let parts: Vec<_> = (0..d.n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| gram_chunk(dm, w2, d, a, e, c * CHUNK..((c + 1) * CHUNK).min(d.n)))
        .collect();
    let mut parts = parts.into_iter();
    let (mut g, mut je_a, mut je_b) = parts.next().expect("at least one sample");
    for (gc, ja, jb) in parts {
        g += gc;
        je_a.iter_mut().zip(&ja).for_each(|(s, v)| *s += v);
        je_b.iter_mut().zip(&jb).for_each(|(s, v)| *s += v);
    }
    // Flat weight index of first-layer entry (h, i) (i = n_in: bias) and of
    // second-layer entry (o, h) (h = n_hidden: bias).
    let ia = |h: usize, i: usize| if i < ni { h * ni + i } else { nh * ni + h };
    let ib = |o: usize, h: usize| {
        if h < nh {
            off_w2 + o * nh + h
        } else {
            off_w2 + no * nh + o
        }
    };
    let gs = |p: usize, q: usize| g[(p, q)];
    let mut w2tw2 = vec![0.0; nh * nh];
    for h in 0..nh {
        for h2 in 0..nh {
            w2tw2[h * nh + h2] = (0..no).map(|o| w2[o * nh + h] * w2[o * nh + h2]).sum();
        }
    }
    for h in 0..nh {
        for i in 0..ri {
            let p = h * ri + i;
            let wp = ia(h, i);
            for h2 in 0..nh {
                for i2 in 0..ri {
                    let q = h2 * ri + i2;
                    jj[(wp, ia(h2, i2))] = w2tw2[h * nh + h2] * gs(p, q);
                }
            }
            for o in 0..no {
                for hb in 0..nb {
                    let v = w2[o * nh + h] * gs(p, na + hb);
                    jj[(wp, ib(o, hb))] = v;
                    jj[(ib(o, hb), wp)] = v;
                }
            }
            je[wp] = je_a[p];
        }
    }
    for o in 0..no {
        for hb in 0..nb {
            for o2 in 0..no {
                for hb2 in 0..nb {
                    jj[(ib(o, hb), ib(o2, hb2))] =
                        if o == o2 { gs(na + hb, na + hb2) } else { 0.0 };
                }
            }
            je[ib(o, hb)] = je_b[o * nb + hb];
        }
    }
    je.norm()
}

/// Trains `net` on scaled `train` data with `trainlm`'s loop; with a validation set,
/// returns the weights of the best validation MSE (early stopping).
pub(crate) fn train_lm(net: &mut Mlp, train: Data, val: Option<Data>, p: &LmParams) -> TrainReport {
    let dm = net.dims();
    let (nh, no) = (dm.n_hidden, dm.n_out);
    let nw = n_weights(dm.n_in, nh, no);
    let norm_t = (train.n * no) as f64;
    let (mut a_cur, mut a_try) = (vec![0.0; train.n * nh], vec![0.0; train.n * nh]);
    let (mut e_cur, mut e_try) = (vec![0.0; train.n * no], vec![0.0; train.n * no]);
    let (mut a_val, mut e_val) = match val {
        Some(v) => (vec![0.0; v.n * nh], vec![0.0; v.n * no]),
        None => (Vec::new(), Vec::new()),
    };
    let mut val_mse =
        |w: &[f64]| val.map(|v| sse(dm, w, v, &mut a_val, &mut e_val) / (v.n * no) as f64);
    let mut jj = DMatrix::<f64>::zeros(nw, nw);
    let mut je = DVector::<f64>::zeros(nw);
    let mut w = net.weights().to_vec();
    let mut w_try = w.clone();
    let mut perf = sse(dm, &w, train, &mut a_cur, &mut e_cur) / norm_t;
    let mut best_v = val_mse(&w);
    let mut best_w = w.clone();
    let (mut best_epoch, mut val_fail) = (0, 0);
    let mut mu = p.mu;
    let mut epoch = 0;
    let (stop, gradient) = loop {
        let grad = normal_equations(dm, &w, train, &a_cur, &e_cur, &mut jj, &mut je);
        let stop = if perf <= p.goal {
            Some(StopReason::Goal)
        } else if epoch == p.epochs {
            Some(StopReason::MaxEpochs)
        } else if grad < p.min_grad {
            Some(StopReason::MinGradient)
        } else if mu > p.mu_max {
            Some(StopReason::MuMax)
        } else if val.is_some() && val_fail >= p.max_fail {
            Some(StopReason::ValidationStop)
        } else {
            None
        };
        if let Some(s) = stop {
            break (s, grad);
        }
        while mu <= p.mu_max {
            let mut mat = jj.clone();
            for q in 0..nw {
                mat[(q, q)] += mu;
            }
            if let Some(ch) = mat.cholesky() {
                let delta = ch.solve(&je);
                if delta.iter().all(|v| v.is_finite()) {
                    for q in 0..nw {
                        w_try[q] = w[q] + delta[q];
                    }
                    let perf2 = sse(dm, &w_try, train, &mut a_try, &mut e_try) / norm_t;
                    if perf2 < perf {
                        std::mem::swap(&mut w, &mut w_try);
                        std::mem::swap(&mut a_cur, &mut a_try);
                        std::mem::swap(&mut e_cur, &mut e_try);
                        perf = perf2;
                        mu = (mu * p.mu_dec).max(1e-20);
                        break;
                    }
                }
            }
            mu *= p.mu_inc;
        }
        epoch += 1;
        if let (Some(v), Some(b)) = (val_mse(&w), best_v) {
            if v < b {
                best_v = Some(v);
                best_w.copy_from_slice(&w);
                best_epoch = epoch;
                val_fail = 0;
            } else if v > b {
                val_fail += 1;
            }
        }
    };
    let (final_w, train_mse) = if val.is_some() {
        let tm = sse(dm, &best_w, train, &mut a_try, &mut e_try) / norm_t;
        (best_w, tm)
    } else {
        best_epoch = epoch;
        (w, perf)
    };
    net.weights_mut().copy_from_slice(&final_w);
    TrainReport {
        epochs: epoch,
        stop,
        best_epoch,
        train_mse,
        val_mse: best_v,
        gradient,
        mu,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mlp::output_jacobian;
    use rand::{Rng, SeedableRng};

    /// The structured `JᵀJ`, `Jᵀe` equal the sums over explicit Jacobian rows.
    #[test]
    fn structured_normal_equations_match_explicit_jacobian() {
        for (ni, nh, no) in [(2, 10, 2), (1, 3, 1), (3, 4, 2), (2, 1, 3)] {
            let net = Mlp::nguyen_widrow(ni, nh, no, 5).unwrap();
            let dm = net.dims();
            let nw = n_weights(ni, nh, no);
            let n = 37;
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
            let x: Vec<f64> = (0..n * ni).map(|_| rng.random_range(-1.0..1.0)).collect();
            let t: Vec<f64> = (0..n * no).map(|_| rng.random_range(-1.0..1.0)).collect();
            let d = Data { x: &x, t: &t, n };
            let (mut a, mut e) = (vec![0.0; n * nh], vec![0.0; n * no]);
            sse(dm, net.weights(), d, &mut a, &mut e);
            let mut jj = DMatrix::zeros(nw, nw);
            let mut je = DVector::zeros(nw);
            let gn = normal_equations(dm, net.weights(), d, &a, &e, &mut jj, &mut je);
            let mut jj_ref = DMatrix::<f64>::zeros(nw, nw);
            let mut je_ref = DVector::<f64>::zeros(nw);
            let mut jac = vec![0.0; no * nw];
            let mut scratch = vec![0.0; nh];
            for k in 0..n {
                output_jacobian(
                    dm,
                    net.weights(),
                    &x[k * ni..(k + 1) * ni],
                    &mut scratch,
                    &mut jac,
                );
                for o in 0..no {
                    let row = &jac[o * nw..(o + 1) * nw];
                    for p in 0..nw {
                        je_ref[p] += row[p] * e[k * no + o];
                        for q in 0..nw {
                            jj_ref[(p, q)] += row[p] * row[q];
                        }
                    }
                }
            }
            assert!((&jj - &jj_ref).abs().max() < 1e-12 * jj_ref.abs().max());
            assert!((&je - &je_ref).abs().max() < 1e-12 * je_ref.abs().max());
            assert!((gn - je_ref.norm()).abs() < 1e-12 * gn);
        }
    }

    /// `n` samples of `sin(2.5 x) + noise·U(−1, 1)` on `x ∈ [−1, 1]` (already scaled).
    fn noisy(n: usize, seed: u64, noise: f64) -> (Vec<f64>, Vec<f64>) {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let x: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let t = x
            .iter()
            .map(|&v| (2.5 * v).sin() + noise * rng.random_range(-1.0..1.0))
            .collect();
        (x, t)
    }

    /// MSE of `net` on `d` by the per-sample public evaluation (`Mlp::eval`), not the
    /// blocked forward pass that training uses.
    fn mse_of(net: &Mlp, d: Data) -> f64 {
        let (ni, no) = (net.n_in(), net.n_out());
        let mut s = 0.0;
        for k in 0..d.n {
            let y = net.eval(&d.x[k * ni..(k + 1) * ni]).unwrap();
            for (yo, to) in y.iter().zip(&d.t[k * no..(k + 1) * no]) {
                s += (to - yo).powi(2);
            }
        }
        s / (d.n * no) as f64
    }

    fn bits(w: &[f64]) -> Vec<u64> {
        w.iter().map(|v| v.to_bits()).collect()
    }

    /// Trains `net0` with a validation set and checks the early-stopping bookkeeping
    /// against an independent record: the weights after `k` epochs, `k = 0..=epochs`,
    /// from runs of `k` epochs without a validation set (validation does not steer the
    /// steps), each scored on the validation set by [`mse_of`]. The best epoch must be
    /// the first epoch of least validation MSE, the returned weights those of that
    /// epoch, and the reported MSEs theirs. Returns the report and the validation MSEs.
    fn train_and_check(
        net0: &Mlp,
        train: Data,
        val: Data,
        p: &LmParams,
    ) -> (TrainReport, Vec<f64>, Vec<Vec<f64>>) {
        let mut net = net0.clone();
        let rep = train_lm(&mut net, train, Some(val), p);
        let mut vs = Vec::new();
        let mut ws = Vec::new();
        for k in 0..=rep.epochs {
            let mut m = net0.clone();
            let r = train_lm(&mut m, train, None, &LmParams { epochs: k, ..*p });
            assert_eq!(r.epochs, k, "the run without validation goes as far");
            vs.push(mse_of(&m, val));
            ws.push(m.weights().to_vec());
        }
        let best = (0..vs.len()).fold(0, |b, k| if vs[k] < vs[b] { k } else { b });
        assert_eq!(rep.best_epoch, best, "best epoch; validation MSEs {vs:?}");
        assert_eq!(
            bits(net.weights()),
            bits(&ws[best]),
            "best weights returned"
        );
        let v = rep.val_mse.unwrap();
        assert!(
            (v - vs[best]).abs() <= 1e-12 * vs[best],
            "{v} vs {}",
            vs[best]
        );
        assert!((rep.train_mse - mse_of(&net, train)).abs() <= 1e-12 * rep.train_mse);
        (rep, vs, ws)
    }

    fn data<'a>(x: &'a [f64], t: &'a [f64]) -> Data<'a> {
        Data { x, t, n: x.len() }
    }

    /// An over-sized net (1-15-1, 46 weights) on 60 noisy samples overfits: the
    /// validation MSE rises `max_fail` = 6 times in a row after its minimum.
    #[test]
    fn validation_stop_returns_the_best_weights() {
        let (xt, tt) = noisy(60, 1, 0.3);
        let (xv, tv) = noisy(60, 2, 0.3);
        let net0 = Mlp::nguyen_widrow(1, 15, 1, 3).unwrap();
        let p = LmParams {
            goal: 0.0,
            ..Default::default()
        };
        let (rep, vs, _) = train_and_check(&net0, data(&xt, &tt), data(&xv, &tv), &p);
        assert_eq!(rep.stop, StopReason::ValidationStop);
        assert_eq!(rep.epochs, rep.best_epoch + p.max_fail);
        assert!(
            vs[rep.best_epoch + 1..]
                .iter()
                .all(|&v| v > vs[rep.best_epoch])
        );
        assert!(rep.best_epoch < rep.epochs);
    }

    /// The epoch limit with a validation set still returns the best weights seen.
    #[test]
    fn epoch_limit_returns_the_best_weights() {
        let (xt, tt) = noisy(60, 1, 0.3);
        let (xv, tv) = noisy(60, 2, 0.3);
        let net0 = Mlp::nguyen_widrow(1, 15, 1, 3).unwrap();
        let p = LmParams {
            epochs: 25,
            goal: 0.0,
            max_fail: 1000,
            ..Default::default()
        };
        let (rep, _, _) = train_and_check(&net0, data(&xt, &tt), data(&xv, &tv), &p);
        assert_eq!(rep.stop, StopReason::MaxEpochs);
        assert_eq!(rep.epochs, 25);
    }

    /// Noise-free data and a reachable goal: training stops at the first epoch whose
    /// training MSE is at most the goal.
    #[test]
    fn goal_stop() {
        let (xt, tt) = noisy(80, 3, 0.0);
        let (xv, tv) = noisy(40, 4, 0.0);
        let net0 = Mlp::nguyen_widrow(1, 5, 1, 1).unwrap();
        let p = LmParams {
            goal: 1e-6,
            max_fail: 1000,
            ..Default::default()
        };
        let (rep, _, ws) = train_and_check(&net0, data(&xt, &tt), data(&xv, &tv), &p);
        assert_eq!(rep.stop, StopReason::Goal);
        let last = Mlp::new(1, 5, 1, ws[rep.epochs].clone()).unwrap();
        let before = Mlp::new(1, 5, 1, ws[rep.epochs - 1].clone()).unwrap();
        assert!(mse_of(&last, data(&xt, &tt)) <= p.goal * (1.0 + 1e-9));
        assert!(mse_of(&before, data(&xt, &tt)) > p.goal);
    }

    /// `‖Jᵀe‖` over the training data, from the explicit Jacobian rows.
    fn gradient_norm(net: &Mlp, d: Data) -> f64 {
        let dm = net.dims();
        let nw = n_weights(dm.n_in, dm.n_hidden, dm.n_out);
        let mut g = vec![0.0; nw];
        let (mut jac, mut a) = (vec![0.0; dm.n_out * nw], vec![0.0; dm.n_hidden]);
        for k in 0..d.n {
            let x = &d.x[k * dm.n_in..(k + 1) * dm.n_in];
            let y = net.eval(x).unwrap();
            output_jacobian(dm, net.weights(), x, &mut a, &mut jac);
            for o in 0..dm.n_out {
                let e = d.t[k * dm.n_out + o] - y[o];
                for q in 0..nw {
                    g[q] += jac[o * nw + q] * e;
                }
            }
        }
        g.iter().map(|v| v * v).sum::<f64>().sqrt()
    }

    /// A small net (1-2-1) on noisy data converges to a stationary point of the
    /// training error: the gradient norm, recomputed from the explicit Jacobian, falls
    /// below `min_grad` at the stop and not one epoch before.
    #[test]
    fn min_gradient_stop() {
        let (xt, tt) = noisy(60, 5, 0.3);
        let (xv, tv) = noisy(40, 6, 0.3);
        let net0 = Mlp::nguyen_widrow(1, 2, 1, 2).unwrap();
        let p = LmParams {
            goal: 0.0,
            min_grad: 1e-5,
            max_fail: 1000,
            ..Default::default()
        };
        let (rep, _, ws) = train_and_check(&net0, data(&xt, &tt), data(&xv, &tv), &p);
        assert_eq!(rep.stop, StopReason::MinGradient);
        let at = |k: usize| Mlp::new(1, 2, 1, ws[k].clone()).unwrap();
        let g_end = gradient_norm(&at(rep.epochs), data(&xt, &tt));
        assert!(g_end < p.min_grad, "{g_end}");
        assert!((g_end - rep.gradient).abs() <= 1e-6 * p.min_grad);
        assert!(gradient_norm(&at(rep.epochs - 1), data(&xt, &tt)) >= p.min_grad);
    }

    /// With a low `μ_max` (1e-2, against the default 1e10), the first epoch in which no
    /// step with `μ ≤ μ_max` lowers the training error ends training: `μ` then exceeds
    /// `μ_max`, and that last epoch left the weights as they were (here the third, after
    /// two successful steps).
    #[test]
    fn mu_max_stop() {
        let (xt, tt) = noisy(60, 7, 0.3);
        let (xv, tv) = noisy(40, 8, 0.3);
        let net0 = Mlp::nguyen_widrow(1, 3, 1, 5).unwrap();
        let p = LmParams {
            goal: 0.0,
            min_grad: 0.0,
            mu_max: 1e-2,
            max_fail: 1000,
            ..Default::default()
        };
        let (rep, _, ws) = train_and_check(&net0, data(&xt, &tt), data(&xv, &tv), &p);
        assert_eq!(rep.stop, StopReason::MuMax);
        assert!(rep.mu > p.mu_max);
        assert_eq!(bits(&ws[rep.epochs]), bits(&ws[rep.epochs - 1]));
        assert!(rep.epochs >= 2, "{rep:?}");
        assert_ne!(bits(&ws[1]), bits(&ws[0]), "a successful first step");
    }

    #[test]
    fn parameter_checks() {
        assert!(LmParams::default().check().is_ok());
        let cases: Vec<(LmParams, &str)> = vec![
            (
                LmParams {
                    epochs: 0,
                    ..Default::default()
                },
                "epochs",
            ),
            (
                LmParams {
                    goal: -1.0,
                    ..Default::default()
                },
                "goal",
            ),
            (
                LmParams {
                    min_grad: f64::NAN,
                    ..Default::default()
                },
                "min_grad",
            ),
            (
                LmParams {
                    mu: 0.0,
                    ..Default::default()
                },
                "mu",
            ),
            (
                LmParams {
                    mu_dec: 1.0,
                    ..Default::default()
                },
                "mu_dec",
            ),
            (
                LmParams {
                    mu_inc: 1.0,
                    ..Default::default()
                },
                "mu_inc",
            ),
            (
                LmParams {
                    mu_max: 1e-4,
                    ..Default::default()
                },
                "mu_max",
            ),
            (
                LmParams {
                    max_fail: 0,
                    ..Default::default()
                },
                "max_fail",
            ),
        ];
        for (p, name) in cases {
            match p.check() {
                Err(DoeError::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
                other => panic!("{name}: {other:?}"),
            }
        }
    }
}
