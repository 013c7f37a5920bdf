//! The allowed ranges of the CLI's own flags, checked before the libraries are called so that
//! every error names the flag, the value as typed, its unit as typed and the allowed range
//! (the libraries speak m/s and component counts; a user types km/h and metres).
//!
//! Single-flag ranges are clap value parsers (clap names the flag and the value as typed);
//! rules that join two flags (`--dt` against `--speed-kmh`, `--length` against `--dx`) are
//! the `check_*` functions, called by the subcommands before any work.

use anyhow::bail;
use covib_road::{DEFAULT_SETTLING, MAX_COMPONENTS, MAX_SAMPLES, RoadSpectrum};

use crate::args::{self, Bound};

/// The ISO 8608 band every CLI road uses, cycles/m.
const N_LO: f64 = RoadSpectrum::DEFAULT_N_LO;
/// See [`N_LO`].
const N_HI: f64 = RoadSpectrum::DEFAULT_N_HI;

/// The most samples `covib study` draws (the paper: 10 000); more would not fit in memory
/// on an ordinary machine (55 variables and 4 responses per sample, 8 bytes each).
pub const MAX_STUDY_SAMPLES: usize = 1_000_000;

/// `x` to `sig` significant digits, rounded toward zero (an upper limit printed this way is
/// itself allowed).
pub fn limit_text(x: f64, sig: i32) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let mag = x.abs().log10().floor() as i32;
    let scale = 10f64.powi(sig - 1 - mag);
    let y = (x * scale).trunc() / scale;
    let decimals = (sig - 1 - mag).max(0) as usize;
    format!("{y:.decimals$}")
}

/// The longest road profile: its `ceil((n_hi − n_lo)·L)` harmonic components stay within
/// covib-road's limit.
pub fn max_road_length() -> f64 {
    let mut l = (MAX_COMPONENTS as f64 / (N_HI - N_LO)).floor();
    while ((N_HI - N_LO) * l).ceil() > MAX_COMPONENTS as f64 {
        l -= 1.0;
    }
    l
}

/// The coarsest road sample spacing `1/(4·n_hi)`, m.
pub fn max_dx() -> f64 {
    1.0 / (4.0 * N_HI)
}

/// `--length` of `covib road`, m.
pub fn road_length() -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
    let max = max_road_length();
    let p = args::number("m", Bound::Open(0.0), Bound::Closed(max));
    move |t: &str| {
        p(t).map_err(|e| {
            format!(
                "{e} (the band {N_LO}-{N_HI} cycles/m takes one harmonic component per \
                 1/L cycles/m, at most {MAX_COMPONENTS} components)"
            )
        })
    }
}

/// `--dx` of `covib road`, m.
pub fn road_dx() -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
    let max = max_dx();
    let p = args::number("m", Bound::Open(0.0), Bound::Unbounded);
    move |t: &str| {
        let dx = p(t)?;
        if dx > max {
            return Err(format!(
                "must be a number > 0 m and <= {} m: the rule dx <= 1/(4·n_hi) with n_hi = \
                 {N_HI} cycles/m keeps four samples on the shortest wave",
                limit_text(max, 6)
            ));
        }
        Ok(dx)
    }
}

/// Rejects a `covib road` profile with more samples than covib-road allows.
pub fn check_road(length: f64, dx: f64) -> anyhow::Result<()> {
    let n = (length / dx + 1e-9).floor() + 1.0;
    if n > MAX_SAMPLES as f64 {
        bail!(
            "--length {} m at --dx {} m would need {} samples, at most {MAX_SAMPLES} are \
             allowed: at this --dx the longest --length is {} m",
            args::typed("length", length),
            args::typed("dx", dx),
            limit_text(n, 6),
            limit_text((MAX_SAMPLES - 1) as f64 * dx, 6)
        );
    }
    Ok(())
}

/// `--speed-kmh` of `covib simulate`, km/h.
pub fn speed_kmh() -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
    args::number("km/h", Bound::Open(0.0), Bound::Unbounded)
}

/// `--duration` of `covib simulate`, s: longer than the settling time.
pub fn duration() -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
    let p = args::number("s", Bound::Open(DEFAULT_SETTLING), Bound::Unbounded);
    move |t: &str| {
        p(t).map_err(|e| {
            format!(
                "{e}: the statistics use only the time after the {DEFAULT_SETTLING} s settling \
                 time"
            )
        })
    }
}

/// `--dt` of `covib simulate`, s.
pub fn time_step() -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
    let p = args::number("s", Bound::Open(0.0), Bound::Unbounded);
    move |t: &str| p(t).map_err(|e| format!("{e} (the Newmark time step)"))
}

/// The rules of `covib simulate` that join flags: the time step resolves the road band at
/// this speed, and the history has a bounded number of samples, enough of them after settling.
pub fn check_simulate(speed_kmh: f64, duration: f64, dt: f64) -> anyhow::Result<()> {
    let v = speed_kmh / 3.6;
    let limit = 1.0 / (10.0 * v * N_HI);
    let (speed_t, dt_t, dur_t) = (
        args::typed("speed_kmh", speed_kmh),
        args::typed("dt", dt),
        args::typed("duration", duration),
    );
    if dt > limit {
        bail!(
            "--dt {dt_t} s is too coarse for --speed-kmh {speed_t} km/h: the rule \
             dt <= 1/(10·v·n_hi) (v = {} m/s, n_hi = {N_HI} cycles/m) allows at most {} s; \
             lower --dt, or --speed-kmh to at most {} km/h at this --dt",
            limit_text(v, 6),
            limit_text(limit, 6),
            limit_text(3.6 / (10.0 * dt * N_HI), 6)
        );
    }
    let n = duration / dt + 1.0;
    if n > MAX_SAMPLES as f64 {
        bail!(
            "--duration {dur_t} s at --dt {dt_t} s would need {} time steps, at most \
             {MAX_SAMPLES} are allowed: at this --dt the longest --duration is {} s",
            limit_text(n, 6),
            limit_text((MAX_SAMPLES - 1) as f64 * dt, 6)
        );
    }
    if (duration - DEFAULT_SETTLING) / dt < 16.0 {
        bail!(
            "--duration {dur_t} s at --dt {dt_t} s leaves fewer than 16 time steps after the \
             {DEFAULT_SETTLING} s settling time: lengthen --duration or shorten --dt"
        );
    }
    Ok(())
}

/// `--span` of `covib sweep`: in (0, 1).
pub fn span() -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
    let p = args::number("", Bound::Open(0.0), Bound::Open(1.0));
    move |t: &str| {
        p(t).map_err(|e| {
            format!(
                "{e}: factors run from 1 - span to 1 + span, so 0 sweeps nothing and 1 or \
                 more would take a parameter to zero or below"
            )
        })
    }
}

/// `--param` of `covib sweep`: no name twice (a name given twice is a typo).
pub fn check_sweep_names(names: &[&str]) -> anyhow::Result<()> {
    for (i, n) in names.iter().enumerate() {
        if names[..i].contains(n) {
            bail!(
                "--param {} names `{n}` twice: each parameter is swept once (was another \
                 name meant?)",
                args::typed("param", names.join(","))
            );
        }
        if n.is_empty() {
            bail!(
                "--param {} has an empty name: give names separated by single commas",
                args::typed("param", names.join(","))
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_are_inside_the_library_rules() {
        let l = max_road_length();
        assert!(((N_HI - N_LO) * l).ceil() <= MAX_COMPONENTS as f64);
        assert!(((N_HI - N_LO) * (l + 1.0)).ceil() > MAX_COMPONENTS as f64);
        assert_eq!(limit_text(0.0883392226, 6), "0.0883392");
        assert_eq!(limit_text(127.208, 4), "127.2");
        assert_eq!(limit_text(5951000.7, 6), "5951000");
    }
}
