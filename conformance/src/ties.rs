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
//! Used by the runtime's test `generated_vs_reference` and the
//! custom-robot example's tests.

use agile_wrist::error::{LEG_SINGULARITY_TOLERANCE as TL, PARALLEL_SINGULARITY_TOLERANCE as TP};
use agile_wrist::validity::{check, check_reach, Validity};
use agile_wrist::ModelError;

/// Relative distance to a threshold within which a figure counts as tied.
///
/// Both engines compute the position figures (rho^2 - D^2, rho^2, det Z) by the same formulas
/// in the same order from the same constants (`reference::positions::reach_figures`), so those
/// are the same bits and the reach margin is never tied ([`REACH_TIE`] = 0). Only
/// det K prod det Z comes from each engine's own axes; measured over the bisected rays of
/// `generated_vs_reference` and the custom robot's boundary rays, the verdicts differed only
/// within 1e-8 relative of its threshold (`engine_decisions` probes this band too). A band of
/// 1e-6, needed before the figures were unified, is no longer accepted.
pub const TIE: f64 = 1e-8;

/// The band of det Z of leg `i`: [`TIE`] (the same bits in both engines; kept as a band so
/// that the decision's handling of a det Z tie stays tested).
fn det_z_band(_v: &Validity, _i: usize) -> f64 {
    TIE
}

/// The band of det K prod det Z is [`TIE`] times max(1, |det K|): K's rows are divided by
/// det Z_i, so where all three legs are near singular (|det K| ~ 1e6) the rounding of det K
/// grows with it.
fn parallel_band(v: &Validity) -> f64 {
    TIE * v.det_k.abs().max(1.0)
}

/// Relative size (to rho^2) of a reach margin rho^2 - D^2 that counts as tied with 0: none,
/// since both engines compute the same bits.
pub const REACH_TIE: f64 = 0.0;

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
