//! The design study of the truck (paper §4.2-4.4, §4.8; MODEL.md §5): Latin hypercube over
//! the 55 study variables, `γ` and `λ` per sample, quadratic-regression contributions and
//! the BPNN `(γ_cab, γ_car) → (λ_cab, λ_car)`.

use rayon::prelude::*;

use covib_vehicle::{ParamSpec, Params, TruckAnalyzer, registry};

use crate::{
    BpnnConfig, DoeError, Interval, QuadraticOptions, QuadraticSurface, Split, TrainedNet,
    contributions, fit_quadratic, latin_hypercube, ranks, train_bpnn,
};

/// Errors of the truck study.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A design-of-experiments step failed (sampling, fit or network).
    #[error(transparent)]
    Doe(#[from] DoeError),
    /// The truck could not be analysed at one sample.
    #[error("sample {index} of the study: {source}")]
    Sample {
        /// The sample's row in `samples.csv` (0-based, header excluded).
        index: usize,
        /// What went wrong.
        source: covib_vehicle::VehicleError,
    },
}

/// `Result` with [`StudyError`].
pub type Result<T> = std::result::Result<T, StudyError>;

/// The four responses of every sample, in `samples.csv` column order.
pub const RESPONSES: [&str; 4] = ["gamma_cab", "gamma_car", "lambda_cab", "lambda_car"];

/// Settings of a study. The same settings give the same numbers on every machine and for
/// any number of threads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudyConfig {
    /// Number of Latin hypercube samples (the paper: 10 000).
    pub samples: usize,
    /// Seed of everything random: the design, the hold-out and the network.
    pub seed: u64,
}

/// The sampled designs and their responses.
#[derive(Debug, Clone, PartialEq)]
pub struct StudySamples {
    /// The study variables, in column order.
    pub variables: Vec<&'static ParamSpec>,
    /// The designs, row-major `n × variables.len()`, in original units.
    pub x: Vec<f64>,
    /// The responses, row-major `n × 4` in [`RESPONSES`] order.
    pub y: Vec<f64>,
}

impl StudySamples {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.y.len() / RESPONSES.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }

    /// Response `k` ([`RESPONSES`] order) of every sample.
    pub fn response(&self, k: usize) -> Vec<f64> {
        self.y
            .iter()
            .skip(k)
            .step_by(RESPONSES.len())
            .copied()
            .collect()
    }

    /// `samples.csv`: every study variable, then the four responses; shortest round-trip
    /// float formatting, so the file is the same byte for byte for the same settings.
    pub fn to_csv(&self) -> String {
        let d = self.variables.len();
        let mut s = String::with_capacity(self.len() * (d + 4) * 20);
        for v in &self.variables {
            s.push_str(v.name);
            s.push(',');
        }
        s.push_str(&RESPONSES.join(","));
        s.push('\n');
        for i in 0..self.len() {
            for v in &self.x[i * d..(i + 1) * d] {
                s.push_str(&format!("{v},"));
            }
            let r = &self.y[i * 4..(i + 1) * 4];
            s.push_str(&format!("{},{},{},{}\n", r[0], r[1], r[2], r[3]));
        }
        s
    }
}

/// Draws the Latin hypercube (seeded) over the 55 study variables within their ±10 %
/// bounds and computes `γ` and `λ` of every sample, in parallel.
///
/// `progress(k)` is called with the number of samples finished so far, from any thread, in
/// no particular order; results do not depend on the number of threads (each sample is
/// computed alone and results are collected in sample order).
///
/// # Errors
/// A zero sample count, or an analysis error at some sample (named by its index).
pub fn sample(config: &StudyConfig, progress: &(dyn Fn(usize) + Sync)) -> Result<StudySamples> {
    let variables: Vec<&'static ParamSpec> = registry::study_variables().collect();
    let d = variables.len();
    let bounds = study_bounds(&variables)?;
    let design = latin_hypercube(config.samples, d, config.seed)?;
    let x = design.map_to(&bounds)?;
    let index: Vec<usize> = variables
        .iter()
        .map(|v| registry::lookup(v.name).map_or(0, |(i, _)| i))
        .collect();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let rows: Vec<Result<[f64; 4]>> = x
        .par_chunks(d)
        .enumerate()
        .map_init(
            || (TruckAnalyzer::new(), Params::baseline()),
            |(analyzer, p), (i, row)| {
                let failed = |source| StudyError::Sample { index: i, source };
                for (&k, &v) in index.iter().zip(row) {
                    p.set_at(k, v).map_err(failed)?;
                }
                let c = analyzer.coefficients(p).map_err(failed)?;
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                if n.is_multiple_of(64) || n == config.samples {
                    progress(n);
                }
                Ok([c.gamma_cab, c.gamma_car, c.lambda_cab, c.lambda_car])
            },
        )
        .collect();
    let mut y = Vec::with_capacity(rows.len() * 4);
    for r in rows {
        y.extend(r?);
    }
    Ok(StudySamples { variables, x, y })
}

fn study_bounds(variables: &[&'static ParamSpec]) -> Result<Vec<Interval>> {
    Ok(variables
        .iter()
        .map(|v| Interval::new(v.lower(), v.upper()))
        .collect::<crate::Result<Vec<_>>>()?)
}

/// One study variable's contribution (MODEL.md §5) to `γ_cab` and `γ_car`.
#[derive(Debug, Clone, PartialEq)]
pub struct ContributionRow {
    /// The variable.
    pub name: &'static str,
    /// Contribution to `γ_cab`, %.
    pub cab: f64,
    /// Contribution to `γ_car`, %.
    pub car: f64,
    /// Rank for `γ_cab` (1 = largest).
    pub rank_cab: usize,
    /// Rank for `γ_car`.
    pub rank_car: usize,
}

/// The quadratic-regression contribution analysis of `γ_cab` and `γ_car` (paper §4.4).
#[derive(Debug, Clone, PartialEq)]
pub struct ContributionStudy {
    /// One row per study variable, in registry order.
    pub rows: Vec<ContributionRow>,
    /// The fitted surface of `γ_cab`.
    pub surface_cab: QuadraticSurface,
    /// The fitted surface of `γ_car`.
    pub surface_car: QuadraticSurface,
}

/// Fits the full quadratic model of `γ_cab` and of `γ_car` over the scaled study
/// variables and derives every variable's contribution.
///
/// # Errors
/// Too few samples for the 1596 terms, or a rank-deficient fit.
pub fn contribution_study(s: &StudySamples, seed: u64) -> Result<ContributionStudy> {
    let bounds = study_bounds(&s.variables)?;
    let opts = QuadraticOptions {
        holdout_fraction: 0.2,
        seed,
    };
    let d = s.variables.len();
    let surface_cab = fit_quadratic(&s.x, &s.response(0), &bounds, &opts)?;
    let surface_car = fit_quadratic(&s.x, &s.response(1), &bounds, &opts)?;
    let cab = contributions(d, surface_cab.coefficients())?;
    let car = contributions(d, surface_car.coefficients())?;
    let (rank_cab, rank_car) = (ranks(&cab), ranks(&car));
    let rows = (0..d)
        .map(|i| ContributionRow {
            name: s.variables[i].name,
            cab: cab[i],
            car: car[i],
            rank_cab: rank_cab[i],
            rank_car: rank_car[i],
        })
        .collect();
    Ok(ContributionStudy {
        rows,
        surface_cab,
        surface_car,
    })
}

/// Trains the paper's 2-10-2 BPNN `(γ_cab, γ_car) → (λ_cab, λ_car)` (§4.3, §4.8) with the
/// MODEL.md §5 split: 10 % test, and 15 % of the rest for validation.
///
/// # Errors
/// As [`train_bpnn`].
pub fn attenuation_network(s: &StudySamples, seed: u64) -> Result<TrainedNet> {
    Ok(attenuation_network_inner(s, seed)?)
}

fn attenuation_network_inner(s: &StudySamples, seed: u64) -> crate::Result<TrainedNet> {
    let n = s.len();
    let mut x = Vec::with_capacity(2 * n);
    let mut t = Vec::with_capacity(2 * n);
    for r in s.y.chunks(4) {
        x.extend([r[0], r[1]]);
        t.extend([r[2], r[3]]);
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
    train_bpnn(&x, &t, 2, 2, &config)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_with_threads(threads: usize, config: &StudyConfig) -> StudySamples {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| sample(config, &|_| {}).unwrap())
    }

    #[test]
    fn samples_are_the_same_for_any_thread_count() {
        let config = StudyConfig {
            samples: 97,
            seed: 7,
        };
        let one = run_with_threads(1, &config);
        let two = run_with_threads(2, &config);
        assert_eq!(one.to_csv(), two.to_csv());
        assert_eq!(one.len(), 97);
        assert_eq!(one.variables.len(), 55);
    }

    #[test]
    fn samples_stay_in_bounds_and_match_a_direct_analysis() {
        let s = sample(
            &StudyConfig {
                samples: 20,
                seed: 3,
            },
            &|_| {},
        )
        .unwrap();
        let d = s.variables.len();
        for i in [0, 11, 19] {
            let mut p = Params::baseline();
            for (v, &x) in s.variables.iter().zip(&s.x[i * d..(i + 1) * d]) {
                assert!(x >= v.lower() && x <= v.upper(), "{} = {x}", v.name);
                p.set(v.name, x).unwrap();
            }
            let c = covib_vehicle::analyze(&p).unwrap().coefficients;
            let got = &s.y[i * 4..i * 4 + 4];
            for (a, b) in [c.gamma_cab, c.gamma_car, c.lambda_cab, c.lambda_car]
                .iter()
                .zip(got)
            {
                assert!((a - b).abs() <= 1e-9 * a.abs());
            }
        }
    }

    #[test]
    fn csv_has_a_header_and_one_row_per_sample() {
        let s = sample(
            &StudyConfig {
                samples: 5,
                seed: 1,
            },
            &|_| {},
        )
        .unwrap();
        let csv = s.to_csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 6);
        assert!(lines[0].starts_with("l1,l2,"));
        assert!(lines[0].ends_with(",gamma_cab,gamma_car,lambda_cab,lambda_car"));
        assert_eq!(lines[1].split(',').count(), 59);
    }

    #[test]
    fn zero_samples_is_an_error() {
        let e = sample(
            &StudyConfig {
                samples: 0,
                seed: 1,
            },
            &|_| {},
        )
        .unwrap_err();
        assert!(matches!(e, StudyError::Doe(_)), "{e}");
    }
}
