//! Many designs at once: [`Analyzer::analyze_batch`], the fast path for design studies.
//!
//! Every design is prepared as by [`Analyzer::analyze`] (its `D_coupled`, its `γ_i`, its
//! matrices `D_coupled − A_i`), every matrix is split into its exactly decoupled subsystems,
//! and each subsystem of `D_coupled` is balanced. The subsystems of every `D_coupled − A_i`
//! take the same scale factors, state by state, instead of being balanced again: they are
//! `D_coupled`'s diagonal blocks with some coupling entries removed, and in a NumPy model
//! of the truck's study (200 designs) their `‖H‖₂` and Smith steps came out as with
//! balancing of their own. The subsystems are then grouped by size, and each group
//! is solved [`LANES`] at a time by the squared Smith solver of [`crate::lyapunov`], one
//! subsystem per SIMD lane; from 24 states on, where the CPU has AVX-512, one subsystem at
//! a time by the single-matrix solver instead (the same bits; its products' wide build is
//! then the faster: 14 % at 36 states, 36 % at 60). A matrix one of whose subsystems the
//! Smith solver hands back (not converged, residual above its bound, stability not proved)
//! is solved whole by the Schur path of [`Analyzer::analyze_schur_into`], which also gives
//! the error where there is one. A
//! design's results depend on that design only, not on the others in the batch.

use std::ops::Range;

use covib_mount::Assembly;

use crate::analyzer::{Analyzer, Coefficients};
use crate::error::Result;
use crate::linalg::balancing::balance_slice;
use crate::linalg::components::Components;
use crate::linalg::lanes::LANES;
use crate::lyapunov::default_iteration_cap;
use crate::lyapunov::smith::{Outcome, SmithBatch, SmithSingle};

/// The smallest subsystem that a batch solves one matrix at a time where the CPU has
/// AVX-512 (the quad products' wide build then beats four lanes of AVX2).
const SINGLE_FROM: usize = 24;

/// One subsystem waiting for the Smith solver.
#[derive(Debug, Clone, Copy)]
struct Problem {
    /// The matrix (index into `BatchWorkspace::matrices`) it belongs to.
    matrix: usize,
    /// Start of its balanced matrix (`m²` entries) and then its scale factors (`m`) in
    /// `BatchWorkspace::data`.
    offset: usize,
}

/// One matrix (`D_coupled` or a `D_coupled − A_i`) of one design.
#[derive(Debug, Clone, Copy)]
struct MatrixSlot {
    /// The design.
    design: usize,
    /// `0` for `D_coupled`, `i + 1` for `D_coupled − A_i`.
    which: usize,
    /// The largest `‖H‖₂` of its subsystems so far.
    norm: f64,
    /// Whether a subsystem went back to the Schur path.
    fallback: bool,
}

/// The buffers of [`Analyzer::analyze_batch`].
#[derive(Debug, Clone, Default)]
pub(crate) struct BatchWorkspace {
    /// The subsystems, all sizes.
    problems: Vec<Problem>,
    /// Balanced subsystem matrices and their scale factors.
    data: Vec<f64>,
    /// The matrices of all prepared designs.
    matrices: Vec<MatrixSlot>,
    /// The problems (indices into `problems`) of each size.
    by_size: Vec<Vec<usize>>,
    /// Whether each design was prepared (its assembly and names are valid).
    prepared: Vec<bool>,
    /// The split of one matrix.
    components: Components,
    /// The balancing scale factor of every state of the design's `D_coupled`, which its
    /// matrices `D_coupled − A_i` reuse.
    scale: Vec<f64>,
    /// Their reciprocals (exact: powers of two).
    inv_scale: Vec<f64>,
    /// The Smith solver.
    smith: SmithBatch,
    /// The Smith solver of one matrix ([`Analyzer::analyze_into`]).
    single: SmithSingle,
    /// Matrices of the last batch the Schur path solved (handed back by the Smith solver).
    handed_back: usize,
    /// Smith steps summed over the last batch's lane groups, and the
    /// number of groups.
    steps: (usize, usize),
}

impl BatchWorkspace {
    /// The queued subsystems, [`LANES`] of one size at a time: by the lanes of the batched
    /// Smith solver, or (`one_at_a_time`) each alone by the single-matrix solver, which
    /// gives the same bits. Marks each matrix with its largest norm, or as handed back.
    fn solve_queued(&mut self, one_at_a_time: bool) {
        let mut outcome = [Outcome::Empty; LANES];
        for m in 1..self.by_size.len() {
            let bucket = std::mem::take(&mut self.by_size[m]);
            for chunk in bucket.chunks(LANES) {
                let mut problems: [(&[f64], &[f64]); LANES] = [(&[], &[]); LANES];
                for (slot, &p) in problems.iter_mut().zip(chunk) {
                    let o = self.problems[p].offset;
                    *slot = (
                        &self.data[o..o + m * m],
                        &self.data[o + m * m..o + m * m + m],
                    );
                }
                let problems = &problems[..chunk.len()];
                if one_at_a_time || (m >= SINGLE_FROM && crate::simd::has_avx512()) {
                    self.single.solve_group(m, problems, &mut outcome);
                } else {
                    self.smith.solve(m, problems, &mut outcome);
                    self.steps.0 += self.smith.steps;
                    self.steps.1 += 1;
                }
                for (&p, result) in chunk.iter().zip(&outcome) {
                    let slot = &mut self.matrices[self.problems[p].matrix];
                    match *result {
                        Outcome::Norm(h) => slot.norm = slot.norm.max(h),
                        _ => slot.fallback = true,
                    }
                }
            }
            self.by_size[m] = bucket;
        }
    }

    /// Empties the queues (keeping their capacity).
    fn clear(&mut self) {
        self.problems.clear();
        self.data.clear();
        self.matrices.clear();
        self.prepared.clear();
        self.handed_back = 0;
        self.steps = (0, 0);
        for bucket in &mut self.by_size {
            bucket.clear();
        }
    }
}

impl Analyzer {
    /// As [`Analyzer::analyze`], writing into `out` (whose vectors are reused): the Smith
    /// solver of [`Analyzer::analyze_batch`] on one matrix at a time, with the same Schur
    /// path for the matrices it hands back, so `λ_i` are the numbers a batch gives this
    /// design, to the bit. No eigenvalues are kept ([`Analyzer::eigenvalues`] is `None`
    /// after it).
    ///
    /// # Errors
    /// As [`Analyzer::analyze`].
    pub fn analyze_into(
        &mut self,
        asm: &Assembly,
        basis: &str,
        sprung: &[&str],
        out: &mut Coefficients,
    ) -> Result<()> {
        self.d_eigenvalues.clear();
        self.d_shapes.clear();
        self.prepare(asm, basis, sprung)?;
        self.gamma_into(&mut out.gamma);
        out.lambda.clear();
        let mut ws = std::mem::take(&mut self.batch);
        ws.clear();
        self.queue_design(&mut ws, 0);
        ws.solve_queued(true);
        let count = self.n_couplings() + 1;
        let settled = self.settle_design(&mut ws, 0..count, &mut out.lambda);
        self.batch = ws;
        settled
    }

    /// `γ_i` and `λ_i` of every assembly of `asms` (basis `basis`, sprung bodies `sprung`,
    /// the same names for all), into `out[k]` for `asms[k]`: the batched fast path for
    /// design studies.
    ///
    /// `out` is resized to `asms.len()`; an entry that holds `Ok` coefficients is reused
    /// (its vectors keep their capacity). `γ_i` are the same numbers as
    /// [`Analyzer::analyze`]'s; `λ_i` come from the Smith solver where every
    /// check passes and from
    /// `analyze`'s own Schur path otherwise, so the errors are `analyze`'s. The two paths
    /// agree to well within `κ(H)·ε` relative: within 1e-11 on the truck anywhere in its
    /// study bounds, about 4e-11 on a random layout with `κ(H) ≈ 4·10⁶`, where the Schur
    /// path and a Kronecker solve differ as much (`tests/batch.rs`). A design's
    /// results do not depend on the other designs of the batch, nor on their order.
    pub fn analyze_batch(
        &mut self,
        asms: &[Assembly],
        basis: &str,
        sprung: &[&str],
        out: &mut Vec<Result<Coefficients>>,
    ) {
        out.truncate(asms.len());
        while out.len() < asms.len() {
            out.push(Ok(Coefficients::default()));
        }
        let mut ws = std::mem::take(&mut self.batch);
        ws.clear();
        // prepare every design and queue its subsystems
        for (k, asm) in asms.iter().enumerate() {
            if let Err(e) = self.prepare(asm, basis, sprung) {
                out[k] = Err(e);
                ws.prepared.push(false);
                continue;
            }
            ws.prepared.push(true);
            if out[k].is_err() {
                out[k] = Ok(Coefficients::default());
            }
            if let Ok(c) = &mut out[k] {
                self.gamma_into(&mut c.gamma);
                c.lambda.clear();
            }
            self.queue_design(&mut ws, k);
        }
        ws.solve_queued(false);
        // the matrices the Smith solver handed back, whole, by the Schur path; then λ
        let mut first = 0;
        while first < ws.matrices.len() {
            let design = ws.matrices[first].design;
            let count = sprung.len() + 1;
            let slots = first..first + count;
            first += count;
            if ws.matrices[slots.clone()].iter().any(|m| m.fallback) {
                // rebuild this design's matrices for the handed-back ones (the preparation
                // succeeded once on the same input; an error is kept anyway)
                if let Err(e) = self.prepare(&asms[design], basis, sprung) {
                    out[design] = Err(e);
                    continue;
                }
            }
            let settled = match &mut out[design] {
                Ok(c) => self.settle_design(&mut ws, slots, &mut c.lambda),
                Err(_) => Ok(()),
            };
            if let Err(e) = settled {
                out[design] = Err(e);
            }
        }
        self.batch = ws;
        // the eigenvalues of an earlier `analyze_into` belong to no design of this batch
        self.d_eigenvalues.clear();
        self.d_shapes.clear();
    }

    /// Queues the matrices of the prepared design `k` (`D_coupled`, then every
    /// `D_coupled − A_i`) and their subsystems, balanced, into `ws`.
    fn queue_design(&mut self, ws: &mut BatchWorkspace, k: usize) {
        let ns = self.n_states();
        for which in 0..=self.n_couplings() {
            if which > 0 {
                self.build_removed(which - 1);
            }
            let matrix = ws.matrices.len();
            ws.matrices.push(MatrixSlot {
                design: k,
                which,
                norm: 0.0,
                fallback: false,
            });
            let src = self.matrix(which);
            ws.components.split(src, ns, &self.idx_all);
            if which == 0 {
                ws.scale.clear();
                ws.scale.resize(ns, 1.0);
                ws.inv_scale.clear();
                ws.inv_scale.resize(ns, 1.0);
            }
            for c in 0..ws.components.len() {
                let members = ws.components.members(c);
                let m = members.len();
                let offset = ws.data.len();
                // entry (i, j) times s_j / s_i, exact (powers of two): D_coupled's
                // scale factors for a block of D_coupled − A_i, still 1 for D_coupled
                let (scale, inv_scale) = (&ws.scale, &ws.inv_scale);
                for &j in members {
                    let col = &src[j * ns..(j + 1) * ns];
                    let sj = scale[j];
                    ws.data
                        .extend(members.iter().map(|&i| col[i] * sj * inv_scale[i]));
                }
                if which == 0 {
                    // D_coupled's blocks balanced, their scale factors kept per state
                    ws.data.resize(offset + m * m + m, 0.0);
                    let (t, s) = ws.data[offset..].split_at_mut(m * m);
                    balance_slice(t, m, s);
                    for (&i, &si) in members.iter().zip(s.iter()) {
                        ws.scale[i] = si;
                        ws.inv_scale[i] = 1.0 / si;
                    }
                } else {
                    ws.data.extend(members.iter().map(|&i| ws.scale[i]));
                }
                if ws.by_size.len() <= m {
                    ws.by_size.resize(m + 1, Vec::new());
                }
                ws.by_size[m].push(ws.problems.len());
                ws.problems.push(Problem { matrix, offset });
            }
        }
    }

    /// The matrices `ws.matrices[slots]` of the design `self` is prepared with: those the
    /// Smith solver handed back solved whole by the Schur path (the first error in the
    /// order of the matrices is the design's), then `λ_i` onto `lambda` (eq 28).
    fn settle_design(
        &mut self,
        ws: &mut BatchWorkspace,
        slots: Range<usize>,
        lambda: &mut Vec<f64>,
    ) -> Result<()> {
        let ns = self.n_states();
        let cap = default_iteration_cap(ns);
        for idx in slots.clone() {
            let slot = ws.matrices[idx];
            if !slot.fallback {
                continue;
            }
            if slot.which > 0 {
                self.build_removed(slot.which - 1);
            }
            let src = if slot.which == 0 {
                &self.d[..ns * ns]
            } else {
                &self.d_removed[..ns * ns]
            };
            let h = self.lyap.norm_of_submatrix(src, ns, &self.idx_all, cap)?;
            ws.matrices[idx].norm = h;
            ws.matrices[idx].fallback = false;
            ws.handed_back += 1;
        }
        let h_full = ws.matrices[slots.start].norm;
        lambda.extend(
            ws.matrices[slots.start + 1..slots.end]
                .iter()
                .map(|m| h_full / m.norm),
        );
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A batch of chains with subsystems of 36 states gives the same bits whether they go
    /// through the lanes (no AVX-512) or one at a time (with it, on a CPU that has it).
    #[test]
    fn large_subsystems_get_the_same_bits_either_way() {
        let (basis, sprung) = covib_testkit::systems::chain_names(6);
        let sprung: Vec<&str> = sprung.iter().map(String::as_str).collect();
        let asms: Vec<Assembly> = (0..5)
            .map(|s| covib_testkit::systems::body_chain(6, 40 + s))
            .collect();
        let run = |avx2: bool| {
            crate::simd::FORCE_AVX2.with(|f| f.set(avx2));
            let mut out = Vec::new();
            let mut an = Analyzer::new();
            an.analyze_batch(&asms, &basis, &sprung, &mut out);
            crate::simd::FORCE_AVX2.with(|f| f.set(false));
            let sizes = an
                .batch
                .by_size
                .iter()
                .enumerate()
                .filter(|(_, b)| !b.is_empty());
            let largest = sizes.map(|(m, _)| m).max().unwrap();
            let bits: Vec<u64> = out
                .into_iter()
                .flat_map(|r| r.unwrap().lambda)
                .map(f64::to_bits)
                .collect();
            (largest, bits)
        };
        let (largest, lanes) = run(true);
        assert!(largest >= SINGLE_FROM, "{largest} states");
        assert_eq!(run(false).1, lanes);
    }

    /// How many subsystems of seeded body chains the Smith solver hands back, per size
    /// (tuning only: `cargo test -p covib-coupling --release -- --ignored --nocapture
    /// fallback_share`).
    #[test]
    #[ignore]
    fn fallback_share() {
        for bodies in [2usize, 3, 6, 10] {
            let (basis, sprung) = covib_testkit::systems::chain_names(bodies);
            let sprung: Vec<&str> = sprung.iter().map(String::as_str).collect();
            let asms: Vec<Assembly> = (0..8)
                .map(|s| covib_testkit::systems::body_chain(bodies, 2015 + s))
                .collect();
            let mut an = Analyzer::new();
            let mut out = Vec::new();
            an.analyze_batch(&asms, &basis, &sprung, &mut out);
            let ws = &an.batch;
            let back = ws.handed_back;
            println!(
                "{} states: {} matrices, {} subsystems, {back} handed back, {:.1} Smith steps per lane group",
                6 * bodies,
                ws.matrices.len(),
                ws.problems.len(),
                ws.steps.0 as f64 / ws.steps.1 as f64
            );
        }
    }
}
