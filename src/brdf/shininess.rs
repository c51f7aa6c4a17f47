//! Shininess in one unit: the half-falloff angle β, at which a facet
//! distribution falls to 1/2, and its conversions to each model's parameter.
//!
//! A material gives its shininess once, as any of `c1`, `c2`, `c3` or `beta`;
//! every model of a comparison then uses the parameter with the same β, so
//! their highlights have the same size. The conversions are not in the
//! per-pixel path and are computed in f64.
//!
//! | from β | formula | stable form used |
//! |---|---|---|
//! | c1 (18) | −ln 2 / ln(cos β) | −ln 2 / ln_1p(−2 sin²(β/2)) |
//! | c2 (19) | √(ln 2) / β | the same |
//! | c3 (20) | √((cos²β − 1) / (cos²β − √2)) | sin β / √(√2 − 1 + sin²β) |
//!
//! The numbers are those of `docs/models.md`, which also gives the inverses
//! (18b), (20b). D3 has a β only while c3 < 2^(−1/4) ≈ 0.841: a duller D3
//! never falls to 1/2.

use std::f64::consts::{LN_2, SQRT_2};
use std::fmt;

/// D3 reaches 1/2 (has a half-falloff angle) only for c3 below 2^(−1/4).
pub const C3_WITH_HALF_FALLOFF: f32 = 0.840_896_4;

/// c1 = −ln 2 / ln(cos β) (18), computed as (18a): the exponent at which
/// cos(α)^c1 is 1/2 at α = β.
pub fn c1_from_beta(beta: f32) -> f32 {
    let half = 0.5 * f64::from(beta);
    // ln(cos β) = ln(1 − 2 sin²(β/2)) without the cancellation of cos β − 1.
    (-LN_2 / (-2.0 * half.sin().powi(2)).ln_1p()) as f32
}

/// β = acos(2^(−1/c1)), computed as (18b) 2·asin(√((1 − 2^(−1/c1))/2)).
pub fn beta_from_c1(c1: f32) -> f32 {
    let one_minus_cos = -(-LN_2 / f64::from(c1)).exp_m1();
    (2.0 * (0.5 * one_minus_cos).sqrt().asin()) as f32
}

/// c2 = √(ln 2) / β (19): the Gaussian exp(−(c2·α)²) is 1/2 at α = β.
pub fn c2_from_beta(beta: f32) -> f32 {
    (LN_2.sqrt() / f64::from(beta)) as f32
}

/// β = √(ln 2) / c2 (19).
pub fn beta_from_c2(c2: f32) -> f32 {
    (LN_2.sqrt() / f64::from(c2)) as f32
}

/// c3 = √((cos²β − 1)/(cos²β − √2)) (20) = sin β / √(√2 − 1 + sin²β) (20a): D3
/// is 1/2 at α = β.
pub fn c3_from_beta(beta: f32) -> f32 {
    let sin = f64::from(beta).sin();
    (sin / (SQRT_2 - 1.0 + sin * sin).sqrt()) as f32
}

/// β = asin(√(c3²(√2 − 1)/(1 − c3²))) (20b), or None when c3 ≥ 2^(−1/4) and
/// D3 has no β.
pub fn beta_from_c3(c3: f32) -> Option<f32> {
    let c3_2 = f64::from(c3).powi(2);
    let sin2 = c3_2 * (SQRT_2 - 1.0) / (1.0 - c3_2);
    (c3_2 < 1.0 && sin2 < 1.0).then(|| sin2.sqrt().asin() as f32)
}

/// A material's shininess, in whichever unit it was given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shininess {
    /// The D1 / Phong exponent, in (0, 1e9].
    C1(f32),
    /// The D2 Gaussian's inverse width per radian, in (0, 1e9].
    C2(f32),
    /// The D3 eccentricity, in [1e-4, 1].
    C3(f32),
    /// The half-falloff angle β in radians, in [1e-5, π/2).
    Beta(f32),
}

/// A model parameter that is out of range, or a shininess that cannot be converted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParameterError {
    /// A parameter outside its range.
    OutOfRange {
        /// `c1`, `c2`, `c3` or `beta`.
        parameter: &'static str,
        /// The value given (β in degrees).
        value: f32,
        /// The range, for the message.
        range: &'static str,
    },
    /// c3 is too dull for D3 to fall to 1/2, so no other model can match it.
    NoHalfFalloff {
        /// The c3 given.
        c3: f32,
    },
    /// Phong uses a half falloff of 2β, which must stay below 90°.
    TooDullForPhong {
        /// β in degrees.
        beta_deg: f32,
    },
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            ParameterError::OutOfRange {
                parameter,
                value,
                range,
            } => {
                write!(
                    f,
                    "{parameter} = {value} is out of range: it must be in {range}"
                )
            }
            ParameterError::NoHalfFalloff { c3 } => write!(
                f,
                "c3 = {c3} has no half-falloff angle (D3 falls to 1/2 only while c3 < {C3_WITH_HALF_FALLOFF}), \
                 so the other models cannot be given the same shininess; use c3 < {C3_WITH_HALF_FALLOFF} \
                 or render only torrance-sparrow with d3"
            ),
            ParameterError::TooDullForPhong { beta_deg } => write!(
                f,
                "beta = {beta_deg}° is too dull for phong, whose exponent has the half falloff 2·beta \
                 (R·E spreads twice as fast as N·H); 2·beta must stay below 90°"
            ),
        }
    }
}

impl std::error::Error for ParameterError {}

impl Shininess {
    /// Check the value against its range.
    pub fn validate(self) -> Result<Shininess, ParameterError> {
        let (parameter, value, ok, range) = match self {
            Shininess::C1(c1) => ("c1", c1, c1 > 0.0 && c1 <= 1e9, "(0, 1e9]"),
            Shininess::C2(c2) => ("c2", c2, c2 > 0.0 && c2 <= 1e9, "(0, 1e9]"),
            Shininess::C3(c3) => ("c3", c3, (1e-4..=1.0).contains(&c3), "[1e-4, 1]"),
            Shininess::Beta(beta) => {
                let ok = (1e-5..std::f32::consts::FRAC_PI_2).contains(&beta);
                ("beta", beta.to_degrees(), ok, "[0.00057°, 90°)")
            }
        };
        if ok {
            Ok(self)
        } else {
            Err(ParameterError::OutOfRange {
                parameter,
                value,
                range,
            })
        }
    }

    /// The half-falloff angle β in radians.
    pub fn beta(self) -> Result<f32, ParameterError> {
        match self {
            Shininess::C1(c1) => Ok(beta_from_c1(c1)),
            Shininess::C2(c2) => {
                // D2 falls to 1/2 before 90° only for c2 > 2√(ln 2)/π ≈ 0.530; a
                // duller Gaussian's β = √(ln 2)/c2 lies past 90°, which made c1
                // NaN and c3 wrong (c2 = 0.3 gave c3 = 0.486): it has no β.
                let beta = beta_from_c2(c2);
                if beta < std::f32::consts::FRAC_PI_2 {
                    Ok(beta)
                } else {
                    Err(ParameterError::OutOfRange {
                        parameter: "c2",
                        value: c2,
                        range: "(0.530, 1e9] to give another model the same shininess",
                    })
                }
            }
            Shininess::C3(c3) => beta_from_c3(c3).ok_or(ParameterError::NoHalfFalloff { c3 }),
            Shininess::Beta(beta) => Ok(beta),
        }
    }

    /// The D1 / Blinn-Phong exponent c1 (the given one, or converted through β).
    pub fn c1(self) -> Result<f32, ParameterError> {
        match self {
            Shininess::C1(c1) => Ok(c1),
            _ => Ok(c1_from_beta(self.beta()?)),
        }
    }

    /// The D2 parameter c2.
    pub fn c2(self) -> Result<f32, ParameterError> {
        match self {
            Shininess::C2(c2) => Ok(c2),
            _ => Ok(c2_from_beta(self.beta()?)),
        }
    }

    /// The D3 eccentricity c3.
    pub fn c3(self) -> Result<f32, ParameterError> {
        match self {
            Shininess::C3(c3) => Ok(c3),
            _ => Ok(c3_from_beta(self.beta()?)),
        }
    }

    /// Phong's exponent (docs/models.md (25)): the c1 whose half falloff is 2β, since the angle
    /// between R and E is about twice the angle between N and H.
    pub fn phong_c1(self) -> Result<f32, ParameterError> {
        let beta = self.beta()?;
        if 2.0 * beta >= std::f32::consts::FRAC_PI_2 {
            return Err(ParameterError::TooDullForPhong {
                beta_deg: beta.to_degrees(),
            });
        }
        Ok(c1_from_beta(2.0 * beta))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f32, b: f64) -> f64 {
        ((f64::from(a) - b) / b).abs()
    }

    #[test]
    fn c1_matches_the_defining_formula() {
        for beta_deg in [1.0f64, 10.0, 13.9, 45.0, 80.0] {
            let beta = beta_deg.to_radians();
            let expected = -LN_2 / beta.cos().ln();
            assert!(
                rel(c1_from_beta(beta as f32), expected) < 1e-5,
                "beta {beta_deg}"
            );
        }
    }

    #[test]
    fn c3_matches_the_defining_formula() {
        for beta_deg in [1.0f64, 10.0, 13.9, 45.0, 80.0] {
            let cos2 = beta_deg.to_radians().cos().powi(2);
            let expected = ((cos2 - 1.0) / (cos2 - SQRT_2)).sqrt();
            assert!(rel(c3_from_beta(beta_deg.to_radians() as f32), expected) < 1e-5);
        }
    }

    #[test]
    fn conversions_round_trip() {
        for beta_deg in [0.01f32, 0.1, 1.0, 5.0, 13.9, 30.0, 60.0, 89.0] {
            let beta = beta_deg.to_radians();
            assert!(
                rel(beta_from_c1(c1_from_beta(beta)), beta.into()) < 1e-4,
                "c1 at {beta_deg}"
            );
            assert!(
                rel(beta_from_c2(c2_from_beta(beta)), beta.into()) < 1e-6,
                "c2 at {beta_deg}"
            );
            let back = beta_from_c3(c3_from_beta(beta)).unwrap();
            assert!(rel(back, beta.into()) < 1e-4, "c3 at {beta_deg}");
        }
    }

    #[test]
    fn the_papers_c3_of_035_is_a_beta_of_about_14_degrees() {
        // cos²β = (1 − √2·0.1225)/(1 − 0.1225) = 0.942 175, β = 13.914°.
        let beta = beta_from_c3(0.35).unwrap().to_degrees();
        assert!((beta - 13.914).abs() < 1e-3, "{beta}");
    }

    #[test]
    fn dull_c3_has_no_beta() {
        assert!(beta_from_c3(0.84).is_some());
        assert_eq!(beta_from_c3(0.842), None);
        assert_eq!(beta_from_c3(1.0), None);
        assert_eq!(
            Shininess::C3(0.9).c1(),
            Err(ParameterError::NoHalfFalloff { c3: 0.9 })
        );
        assert_eq!(Shininess::C3(0.9).c3(), Ok(0.9));
    }

    #[test]
    fn phong_uses_twice_beta() {
        let s = Shininess::Beta(10f32.to_radians());
        let expected = c1_from_beta(20f32.to_radians());
        assert_eq!(s.phong_c1(), Ok(expected));
        // For small β, cos 2β ≈ 1 − 2β² against 1 − β²/2: the exponent is about c1/4.
        let small = Shininess::Beta(1f32.to_radians());
        let ratio = small.c1().unwrap() / small.phong_c1().unwrap();
        assert!((ratio - 4.0).abs() < 0.01, "{ratio}");
        assert!(matches!(
            Shininess::Beta(50f32.to_radians()).phong_c1(),
            Err(ParameterError::TooDullForPhong { .. })
        ));
    }

    #[test]
    fn ranges_are_checked() {
        assert!(Shininess::C3(0.0).validate().is_err());
        assert!(Shininess::C3(1.5).validate().is_err());
        assert!(Shininess::C1(-1.0).validate().is_err());
        assert!(Shininess::C1(f32::NAN).validate().is_err());
        assert!(
            Shininess::Beta(std::f32::consts::FRAC_PI_2)
                .validate()
                .is_err()
        );
        assert!(Shininess::C3(1.0).validate().is_ok());
    }
}
