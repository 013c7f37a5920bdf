//! ISO 8608 road classes and the displacement PSD `G_d(n)`.

use crate::error::{Result, RoadError};
use std::fmt;
use std::str::FromStr;

/// Reference spatial frequency `n0` of ISO 8608, cycles/m.
pub const N0: f64 = 0.1;

/// An ISO 8608 road class, A (best) to H (worst).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RoadClass {
    /// `G_d(n0) = 16e-6 m³`.
    A,
    /// `G_d(n0) = 64e-6 m³`.
    B,
    /// `G_d(n0) = 256e-6 m³`.
    C,
    /// `G_d(n0) = 1024e-6 m³`.
    D,
    /// `G_d(n0) = 4096e-6 m³`.
    E,
    /// `G_d(n0) = 16384e-6 m³`.
    F,
    /// `G_d(n0) = 65536e-6 m³`.
    G,
    /// `G_d(n0) = 262144e-6 m³`.
    H,
}

impl RoadClass {
    /// Every class, A to H.
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    /// The standard's geometric-mean `G_d(n0)` of the class, m³ (ISO 8608 Table 1;
    /// MODEL.md §4): `16·4^i × 1e-6` for class index `i` = 0 (A) .. 7 (H).
    pub fn g_d_n0(self) -> f64 {
        16e-6 * 4f64.powi(self as i32)
    }

    /// The class letter.
    pub fn letter(self) -> char {
        (b'A' + self as u8) as char
    }
}

impl fmt::Display for RoadClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.letter())
    }
}

impl FromStr for RoadClass {
    type Err = RoadError;

    /// Parses `A`..`H` (case-insensitive).
    fn from_str(s: &str) -> Result<Self> {
        let t = s.trim();
        let mut chars = t.chars();
        if let (Some(c), None) = (chars.next(), chars.next()) {
            let c = c.to_ascii_uppercase();
            if ('A'..='H').contains(&c) {
                return Ok(RoadClass::ALL[(c as u8 - b'A') as usize]);
            }
        }
        Err(RoadError::UnknownClass {
            given: s.to_string(),
        })
    }
}

/// The one-sided displacement PSD of ISO 8608,
/// `G_d(n) = G_d(n0) (n/n0)^-w` (m³), band-limited to `n_lo ≤ n ≤ n_hi` (cycles/m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadSpectrum {
    /// `G_d(n0)`, m³.
    pub g_d_n0: f64,
    /// Waviness exponent `w` (ISO 8608: 2).
    pub waviness: f64,
    /// Lower band edge, cycles/m.
    pub n_lo: f64,
    /// Upper band edge, cycles/m.
    pub n_hi: f64,
}

impl RoadSpectrum {
    /// Default lower band edge `n_lo = 0.011` cycles/m (MODEL.md §4).
    pub const DEFAULT_N_LO: f64 = 0.011;
    /// Default upper band edge `n_hi = 2.83` cycles/m (MODEL.md §4).
    pub const DEFAULT_N_HI: f64 = 2.83;

    /// The class's spectrum with `w = 2` and the default band.
    pub fn iso8608(class: RoadClass) -> Self {
        RoadSpectrum {
            g_d_n0: class.g_d_n0(),
            waviness: 2.0,
            n_lo: Self::DEFAULT_N_LO,
            n_hi: Self::DEFAULT_N_HI,
        }
    }

    /// Checks `0 < n_lo < n_hi` (finite), `w > 0` and `G_d(n0) > 0`.
    pub fn validate(&self) -> Result<()> {
        if !(self.n_lo.is_finite()
            && self.n_hi.is_finite()
            && self.n_lo > 0.0
            && self.n_lo < self.n_hi)
        {
            return Err(RoadError::InvalidBand {
                n_lo: self.n_lo,
                n_hi: self.n_hi,
            });
        }
        if !(self.waviness.is_finite() && self.waviness > 0.0) {
            return Err(RoadError::InvalidWaviness {
                value: self.waviness,
            });
        }
        if !(self.g_d_n0.is_finite() && self.g_d_n0 > 0.0) {
            return Err(RoadError::UnknownClass {
                given: format!("G_d(n0) = {}", self.g_d_n0),
            });
        }
        Ok(())
    }

    /// `G_d(n)` inside the band, 0 outside, m³.
    pub fn g_d(&self, n: f64) -> f64 {
        if n < self.n_lo || n > self.n_hi {
            0.0
        } else {
            self.g_d_n0 * (n / N0).powf(-self.waviness)
        }
    }

    /// The band's variance `∫ G_d(n) dn` over `[n_lo, n_hi]`, m² (closed form).
    pub fn variance(&self) -> f64 {
        let w = self.waviness;
        let c = self.g_d_n0 * N0.powf(w);
        if (w - 1.0).abs() < 1e-12 {
            c * (self.n_hi / self.n_lo).ln()
        } else {
            c * (self.n_hi.powf(1.0 - w) - self.n_lo.powf(1.0 - w)) / (1.0 - w)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn class_values_are_iso8608_geometric_means() {
        // ISO 8608:1995 Table 1 (MODEL.md §4): geometric means of G_d(n0), 1e-6 m³.
        let expected = [
            16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0, 65536.0, 262144.0,
        ];
        for (c, e) in RoadClass::ALL.iter().zip(expected) {
            assert!((c.g_d_n0() - e * 1e-6).abs() < 1e-18, "{c}");
        }
    }

    #[test]
    fn parse_and_display() {
        for c in RoadClass::ALL {
            assert_eq!(c.to_string().parse::<RoadClass>().unwrap(), c);
            assert_eq!(
                c.to_string().to_lowercase().parse::<RoadClass>().unwrap(),
                c
            );
        }
        for bad in ["", "I", "AB", "b2", "Z", " "] {
            let e = bad.parse::<RoadClass>().unwrap_err();
            assert!(matches!(e, RoadError::UnknownClass { .. }), "{bad}");
            assert!(e.to_string().contains("A, B, C"), "{e}");
        }
    }

    #[test]
    fn variance_matches_quadrature() {
        for w in [1.0, 2.0, 2.5] {
            let s = RoadSpectrum {
                waviness: w,
                ..RoadSpectrum::iso8608(RoadClass::C)
            };
            // Composite Simpson in ln n, 20000 intervals: an independent quadrature.
            let (a, b) = (s.n_lo.ln(), s.n_hi.ln());
            let m = 20000;
            let h = (b - a) / m as f64;
            let f = |u: f64| s.g_d(u.exp().clamp(s.n_lo, s.n_hi)) * u.exp();
            let mut sum = f(a) + f(b);
            for i in 1..m {
                sum += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
            }
            let q = sum * h / 3.0;
            assert!((q / s.variance() - 1.0).abs() < 1e-9, "w = {w}");
        }
    }

    #[test]
    fn band_and_waviness_are_validated() {
        let base = RoadSpectrum::iso8608(RoadClass::A);
        for (lo, hi) in [
            (0.0, 1.0),
            (-1.0, 1.0),
            (1.0, 1.0),
            (2.0, 1.0),
            (f64::NAN, 1.0),
            (0.1, f64::INFINITY),
        ] {
            let s = RoadSpectrum {
                n_lo: lo,
                n_hi: hi,
                ..base
            };
            assert!(
                matches!(s.validate(), Err(RoadError::InvalidBand { .. })),
                "{lo} {hi}"
            );
        }
        for w in [0.0, -2.0, f64::NAN] {
            let s = RoadSpectrum {
                waviness: w,
                ..base
            };
            assert!(matches!(
                s.validate(),
                Err(RoadError::InvalidWaviness { .. })
            ));
        }
        assert!(base.validate().is_ok());
    }
}
