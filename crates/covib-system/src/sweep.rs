//! One-at-a-time sweeps: parameters scaled together from `1 − span` to `1 + span` times
//! their value, γ and λ of every subsystem at each step (the paper's §4.5-4.7, Figs 5-14).

use covib_coupling::Coefficients;

use crate::analysis::{CouplingRunner, SystemError};
use crate::model::SystemModel;
use crate::problem::{Problem, Problems};

/// One step of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// The factor applied to every swept parameter (1 = unswept).
    pub factor: f64,
    /// γ and λ per subsystem at this step.
    pub coefficients: Coefficients,
    /// `100 (γ_i / γ_i,0 − 1)` per subsystem: the change from the unswept value, %.
    pub gamma_change_pct: Vec<f64>,
    /// `100 (λ_i / λ_i,0 − 1)` per subsystem, %.
    pub lambda_change_pct: Vec<f64>,
}

/// A sweep's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The swept parameters.
    pub names: Vec<String>,
    /// γ and λ at factor 1.
    pub reference: Coefficients,
    /// The steps, from `1 − span` to `1 + span`.
    pub points: Vec<SweepPoint>,
}

impl SystemModel {
    /// Sweeps the parameters `names` together from `(1 − span)` to `(1 + span)` times their
    /// value in `base`, in `steps` equal steps.
    ///
    /// # Errors
    /// Every bad setting at once: an unknown name (with the closest valid one), a name given
    /// twice, `span` not in `(0, 1)` (a zero span sweeps nothing; `1 ± span` must stay
    /// positive), `steps < 2`, no `[coupling]` section; then an analysis error at some step.
    pub fn sweep(
        &self,
        base: &[f64],
        names: &[&str],
        span: f64,
        steps: usize,
    ) -> Result<Sweep, SystemError> {
        let mut problems = Vec::new();
        let mut problem = |message: String| {
            problems.push(Problem {
                at: None,
                entry: String::new(),
                message,
            })
        };
        if names.is_empty() {
            problem("a sweep needs at least one parameter name".into());
        }
        let mut idx = Vec::with_capacity(names.len());
        for (k, n) in names.iter().enumerate() {
            if names[..k].contains(n) {
                problem(format!(
                    "parameter `{n}` is named twice; name each swept parameter once"
                ));
                continue;
            }
            match self.parameters.index(n) {
                Some(i) => idx.push(i),
                None => problem(format!(
                    "unknown parameter `{n}`{}",
                    self.parameters.unknown_hint(n)
                )),
            }
        }
        if !(span.is_finite() && span > 0.0 && span < 1.0) {
            problem(format!(
                "the span must be in (0, 1): above 0 so that something is swept, below 1 so \
                 that every factor 1 ± span stays positive; got {span}"
            ));
        }
        if steps < 2 {
            problem(format!(
                "a sweep needs at least 2 steps (the two ends of the range), got {steps}"
            ));
        }
        if self.coupling.is_none() {
            problem("the system has no [coupling] section, so there is no γ or λ to sweep".into());
        }
        if !problems.is_empty() {
            return Err(Problems::new("sweep", problems).into());
        }
        let mut runner = CouplingRunner::new();
        let reference = runner.coefficients(self, base)?.clone();
        let mut values = base.to_vec();
        let mut points = Vec::with_capacity(steps);
        for k in 0..steps {
            let factor = grid_factor(span, k, steps);
            for &i in &idx {
                values[i] = base[i] * factor;
            }
            let c = runner.coefficients(self, &values)?.clone();
            let change = |now: &[f64], unswept: &[f64]| -> Vec<f64> {
                now.iter()
                    .zip(unswept)
                    .map(|(x, x0)| 100.0 * (x / x0 - 1.0))
                    .collect()
            };
            points.push(SweepPoint {
                factor,
                gamma_change_pct: change(&c.gamma, &reference.gamma),
                lambda_change_pct: change(&c.lambda, &reference.lambda),
                coefficients: c,
            });
        }
        Ok(Sweep {
            names: names.iter().map(|s| s.to_string()).collect(),
            reference,
            points,
        })
    }
}

/// Factor `k` of `steps` evenly spaced over `[1 − span, 1 + span]`, rounded to 12
/// significant digits so that the grid's decimal points are the doubles a user would type
/// (`0.8`, not `0.7999999999999999`); the rounding moves a factor by at most 5e-13
/// relative, far below any design tolerance, and the factor reported is the one applied.
fn grid_factor(span: f64, k: usize, steps: usize) -> f64 {
    let raw = 1.0 - span + 2.0 * span * k as f64 / (steps - 1) as f64;
    format!("{raw:.11e}").parse().unwrap_or(raw)
}

#[cfg(test)]
mod tests {
    use super::grid_factor;

    #[test]
    fn grid_factors_are_the_decimals_a_user_types() {
        // 1 − 0.3 + 0.6·k/6 in plain floating point gives 0.7999999999999999 at k = 1.
        let shown: Vec<String> = (0..7).map(|k| grid_factor(0.3, k, 7).to_string()).collect();
        assert_eq!(shown, ["0.7", "0.8", "0.9", "1", "1.1", "1.2", "1.3"]);
        let shown: Vec<String> = (0..5).map(|k| grid_factor(0.2, k, 5).to_string()).collect();
        assert_eq!(shown, ["0.8", "0.9", "1", "1.1", "1.2"]);
    }
}
