//! The band where the two engines may legitimately give different errors: a validity figure
//! within rounding of its threshold (docs/model.md section 12).
//!
//! The reference and the generated code compute the same figures (rho^2, D^2, rho^2 - D^2,
//! det Z, det K prod det Z) by different formulas, so a figure that lies within rounding of
//! its threshold may fall on either side of it in the two engines. Outside that band the
//! verdicts must be equal. Inside it, a difference is accepted only when each verdict is one
//! the documented decision ([`check`], [`check_reach`]) gives for the generated figures with
//! the tied figures moved to one side or the other of their thresholds: [`tie_verdicts`].
//!
//! Shared by file: the tests' `common` module declares it, the custom-robot example's tests
//! include it with `#[path]`.

#![allow(dead_code)]

use agile_wrist::error::{LEG_SINGULARITY_TOLERANCE as TL, PARALLEL_SINGULARITY_TOLERANCE as TP};
use agile_wrist::validity::{check, check_reach, Validity};
use agile_wrist::ModelError;

/// Relative distance to a threshold within which a figure counts as tied.
///
/// The figures are made of unit vectors and carry a rounding error of a few 1e-16 absolute,
/// a few 1e-9 relative at the thresholds 1e-7 (and 1e-14 for rho^2). Near a leg singularity
/// they are worse conditioned than that: phi10 = atan2(B, A) + ... with A, B of size
/// rho ~ 1e-7 is determined only to about 1e-16 / rho ~ 1e-9 rad, and so is z2. Measured
/// over the bisected rays of `generated_vs_reference` (8,000 states, with a 1e-6 band), the two
/// engines gave different verdicts with the generated figure up to 1.1e-8 (rho^2), 1.8e-7
/// (det Z) and 9.9e-7 (det K prod det Z) relative from its threshold. That is this band; it
/// is an observation about the two engines as they are, not a rounding model.
pub const TIE: f64 = 1e-6;

/// The band of det Z of leg `i`: [`TIE`], or wider near a reach boundary. There det Z is
/// sqrt(rho^2 - D^2) up to a constant factor (docs/model.md section 12: det Z =
/// -m sin(beta) S), the square root of a difference of two numbers of size rho^2 each rounded
/// to about eps rho^2, so its relative error is about eps rho^2 / det Z^2 = 2e-16 rho^2 / 1e-14
/// at the threshold: 0.5 % for rho^2 = 0.23, seen in the custom robot's boundary test.
fn det_z_band(v: &Validity, i: usize) -> f64 {
    let d_sq = v.rho_sq[i] - v.reach[i];
    TIE.max(8.0 * f64::EPSILON * v.rho_sq[i].abs().max(d_sq.abs()) / (TL * TL))
}

/// The band of det K prod det Z is [`TIE`] times max(1, |det K|): the reference builds K from
/// rows divided by det Z_i, and where all three legs are near singular (|det K| ~ 1e6) the
/// engines' figures were seen to differ by 1e-5 relative.
fn parallel_band(v: &Validity) -> f64 {
    TIE * v.det_k.abs().max(1.0)
}

/// Relative size (to rho^2) of a reach margin rho^2 - D^2 that counts as tied with 0: the
/// margin is a difference of two numbers of size rho^2, each rounded to about 1e-16.
pub const REACH_TIE: f64 = 1e-12;

/// `x` lies within `TIE` (relative) of `threshold`.
fn near(x: f64, threshold: f64) -> bool {
    (x - threshold).abs() <= TIE * threshold
}

/// The figures of `v` that are tied with their thresholds, by name and leg, for messages.
pub fn tied_figures(v: &Validity, positions_only: bool) -> Vec<String> {
    let mut out = Vec::new();
    for i in 0..3 {
        let d_sq = v.rho_sq[i] - v.reach[i];
        if near(v.rho_sq[i], TL * TL) {
            out.push(format!("rho^2[{i}] = {:e}", v.rho_sq[i]));
        }
        if near(d_sq, TL * TL) {
            out.push(format!("D^2[{i}] = {d_sq:e}"));
        }
        if v.reach[i].abs() <= REACH_TIE * v.rho_sq[i].abs() {
            out.push(format!("reach[{i}] = {:e}", v.reach[i]));
        }
        if !positions_only && (v.det_z[i].abs() - TL).abs() <= det_z_band(v, i) * TL {
            out.push(format!("det Z[{i}] = {:e}", v.det_z[i]));
        }
    }
    let scaled = (v.det_k * v.det_z[0] * v.det_z[1] * v.det_z[2]).abs();
    if !positions_only && (scaled - TP).abs() <= parallel_band(v) * TP {
        out.push(format!("|det K prod det Z| = {scaled:e}"));
    }
    out
}

/// Every verdict the documented decision gives for `v` with each tied figure moved just
/// below or just above its threshold (all combinations); only `v`'s own verdict when no
/// figure is tied. `positions_only`: the figures of inverse kinematics (reach and rho^2).
pub fn tie_verdicts(v: &Validity, positions_only: bool) -> Vec<Option<ModelError>> {
    let mut variants = vec![*v];
    let mut split = |f: &dyn Fn(&mut Validity, f64)| {
        variants = variants
            .iter()
            .flat_map(|x| {
                [-1.0, 1.0].map(|side| {
                    let mut y = *x;
                    f(&mut y, side);
                    y
                })
            })
            .collect();
    };
    for i in 0..3 {
        let d_sq = v.rho_sq[i] - v.reach[i];
        if near(v.rho_sq[i], TL * TL) {
            // rho^2 across tol^2, D^2 kept.
            split(&|y, side| {
                y.rho_sq[i] = TL * TL * (1.0 + side * 1e-3);
                y.reach[i] = y.rho_sq[i] - d_sq;
            });
        }
        if near(d_sq, TL * TL) {
            split(&|y, side| y.reach[i] = y.rho_sq[i] - TL * TL * (1.0 + side * 1e-3));
        }
        if v.reach[i].abs() <= REACH_TIE * v.rho_sq[i].abs() {
            // Only the sign of the margin matters; D^2 = rho^2 - margin is kept.
            split(&|y, side| y.reach[i] = side * f64::MIN_POSITIVE);
        }
        if !positions_only && (v.det_z[i].abs() - TL).abs() <= det_z_band(v, i) * TL {
            // det K prod det Z kept: it has its own threshold, split below when tied.
            split(&|y, side| {
                let moved =
                    v.det_z[i].signum() * TL * (1.0 + side * 2.0 * det_z_band(v, i).max(1e-3));
                y.det_k *= y.det_z[i] / moved;
                y.det_z[i] = moved;
            });
        }
    }
    let scaled = (v.det_k * v.det_z[0] * v.det_z[1] * v.det_z[2]).abs();
    if !positions_only && (scaled - TP).abs() <= parallel_band(v) * TP {
        split(&|y, side| {
            let now = (y.det_k * y.det_z[0] * y.det_z[1] * y.det_z[2]).abs();
            y.det_k *= TP * (1.0 + side * 1e-3) / now;
        });
    }
    let mut out: Vec<Option<ModelError>> = Vec::new();
    for y in &variants {
        let verdict = if positions_only {
            check_reach(&y.reach, &y.rho_sq).err()
        } else {
            check(y).err()
        };
        if !out.contains(&verdict) {
            out.push(verdict);
        }
    }
    out
}

/// Whether the verdicts `generated` and `reference` agree, or differ only as a rounding tie
/// allows ([`tie_verdicts`] of the generated figures `v` contains both).
pub fn agree_up_to_ties(
    generated: Option<ModelError>,
    reference: Option<ModelError>,
    v: &Validity,
    positions_only: bool,
) -> Agreement {
    if generated == reference {
        return Agreement::Equal;
    }
    let allowed = tie_verdicts(v, positions_only);
    if allowed.contains(&generated) && allowed.contains(&reference) {
        Agreement::Tie(tied_figures(v, positions_only))
    } else {
        Agreement::Differ
    }
}

/// The outcome of [`agree_up_to_ties`].
#[derive(Clone, Debug, PartialEq)]
pub enum Agreement {
    /// Same verdict.
    Equal,
    /// Different verdicts at a rounding tie of the named figures.
    Tie(Vec<String>),
    /// Different verdicts that no tie explains.
    Differ,
}
