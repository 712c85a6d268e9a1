//! Hostile probes of the direct kinematics (issue 16 follow-up): near self-motions at
//! 1e-6 .. 1e-12 rad, against an independent multi-start Levenberg-Marquardt written here.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use agile_wrist::platform::ry;
use agile_wrist::reference::direct_kinematics;
use agile_wrist::reference::DirectError;
use agile_wrist::RobotParams;
use common::{a_10, a_3p, Rng};
use nalgebra::{Matrix3, Rotation3, Vector3};

fn angle_between(r1: &Matrix3<f64>, r2: &Matrix3<f64>) -> f64 {
    let c = ((r1.transpose() * r2).trace() - 1.0) / 2.0;
    let s = (r1.transpose() * r2 - (r1.transpose() * r2).transpose()).norm() / 8f64.sqrt();
    s.atan2(c).abs()
}

struct Closure {
    z2: [Vector3<f64>; 3],
    v: [Vector3<f64>; 3],
    cos_gamma: f64,
}

impl Closure {
    fn new(params: &RobotParams, phi10: [f64; 3]) -> Self {
        Self {
            z2: [0, 1, 2].map(|i| {
                (ry(params.beta) * a_10(params, i, phi10[i]))
                    .row(2)
                    .transpose()
            }),
            v: [0, 1, 2].map(|i| a_3p(params, i).row(2).transpose()),
            cos_gamma: params.gamma.cos(),
        }
    }
    fn residuals(&self, r: &Matrix3<f64>) -> Vector3<f64> {
        Vector3::from_fn(|i, _| self.z2[i].dot(&r.tr_mul(&self.v[i])) - self.cos_gamma)
    }
    fn solve_from(&self, r0: Matrix3<f64>, tol: f64) -> Option<Matrix3<f64>> {
        let turn = |r: &Matrix3<f64>, d: &Vector3<f64>| r * Rotation3::new(*d).matrix();
        let mut r = r0;
        let mut fr = self.residuals(&r);
        let mut lambda = 1e-2;
        for _ in 0..300 {
            if fr.amax() < tol {
                return Some(r);
            }
            let rows = [0, 1, 2].map(|i| self.z2[i].cross(&r.tr_mul(&self.v[i])).transpose());
            let jac = Matrix3::from_rows(&rows);
            let jtj = jac.transpose() * jac;
            let a = jtj + Matrix3::from_diagonal(&jtj.diagonal()) * lambda;
            let step = a.lu().solve(&(-jac.transpose() * fr))?;
            let trial = turn(&r, &step);
            let ft = self.residuals(&trial);
            if ft.norm() < fr.norm() {
                (r, fr) = (trial, ft);
                lambda = (lambda / 4.0).max(1e-14);
            } else {
                lambda *= 3.0;
                if lambda > 1e12 {
                    return None;
                }
            }
        }
        None
    }
}

fn multistart(
    params: &RobotParams,
    phi10: [f64; 3],
    seed: u64,
    starts: usize,
) -> Vec<Matrix3<f64>> {
    let closure = Closure::new(params, phi10);
    let mut rng = Rng::new(seed);
    let mut found: Vec<Matrix3<f64>> = Vec::new();
    for _ in 0..starts {
        if let Some(r) = closure.solve_from(rng.rotation(), 1e-13) {
            if found.iter().all(|s| angle_between(s, &r) > 1e-5) {
                found.push(r);
            }
        }
    }
    found
}

/// Self-motions on the pi/12 grid, as reported by the reference.
fn grid_self_motions(params: &RobotParams, max: usize) -> Vec<[f64; 3]> {
    let step = std::f64::consts::PI / 12.0;
    let mut out = Vec::new();
    for i in 0..24 {
        for j in 0..24 {
            for k in 0..24 {
                let phi = [i, j, k].map(|n| -std::f64::consts::PI + step * n as f64);
                if let Err(DirectError::Continuum { .. }) = direct_kinematics(params, phi, None) {
                    out.push(phi);
                    if out.len() >= max {
                        return out;
                    }
                }
            }
        }
    }
    out
}

#[test]
#[ignore = "slow hostile probe (issue 16 follow-up); run with --ignored"]
fn near_self_motions_against_multistart() {
    let params = RobotParams::agile_wrist();
    let motions = grid_self_motions(&params, 400);
    println!("{} self-motions", motions.len());
    let mut rng = Rng::new(7);
    let mut problems = 0;
    let mut counts = std::collections::BTreeMap::new();
    for (n, base) in motions.iter().enumerate() {
        if n % 10 != 0 {
            continue;
        }
        for eps in [1e-3, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 1e-7, 1e-8, 1e-10, 1e-12] {
            let d = rng.direction();
            let phi = [
                base[0] + eps * d.x,
                base[1] + eps * d.y,
                base[2] + eps * d.z,
            ];
            let result = direct_kinematics(&params, phi, None);
            let key = match &result {
                Ok(list) => format!("eps {eps:e}: list {}", list.len()),
                Err(DirectError::Continuum {
                    self_motion: Some(_),
                }) => format!("eps {eps:e}: continuum"),
                Err(e) => format!("eps {eps:e}: {e}"),
            };
            *counts.entry(key.clone()).or_insert(0) += 1;
            if let Err(DirectError::Continuum {
                self_motion: Some(m),
            }) = &result
            {
                if eps >= 1e-7 && n % 40 == 0 {
                    let ms = multistart(&params, phi, 13, 600);
                    // the arc: from the member, 1e-2 rad about the axis, then LM to 1e-13
                    let closure = Closure::new(&params, phi);
                    let member = m.member.to_rotation_matrix().matrix().transpose();
                    let turned = member * Rotation3::new(m.axis * 1e-2).matrix().transpose();
                    let arc_res = closure.residuals(&turned).amax();
                    let member_back = closure.solve_from(member, 1e-13);
                    println!(
                        "CONTINUUM at phi {phi:?} eps {eps:e} from {base:?}: member residual {:.1e}; residual 1e-2 rad along the axis (no polish) {arc_res:.1e}; multistart finds {} distinct at 1e-13; member polishes: {}",
                        m.residual,
                        ms.len(),
                        member_back.map_or("no".to_string(), |r| format!("{:.1e} rad away", angle_between(&r, &member)))
                    );
                }
            }
            if let Ok(list) = &result {
                if list.len() > 8 {
                    println!("MORE THAN 8 at {phi:?}");
                    problems += 1;
                }
                for (a, x) in list.iter().enumerate() {
                    for y in &list[a + 1..] {
                        if angle_between(&x.r, &y.r) < 1e-5 {
                            println!("DUPLICATE at {phi:?}");
                            problems += 1;
                        }
                    }
                }
                let ms = multistart(&params, phi, 11, 400);
                for s in &ms {
                    let near = list
                        .iter()
                        .map(|a| angle_between(&a.r, s))
                        .fold(f64::INFINITY, f64::min);
                    if near > 1e-6 {
                        println!(
                            "MISSING: phi {phi:?} (eps {eps:e} from {base:?}): multistart solution {:.3e} rad from every one of {} listed, residual {:.1e}",
                            near,
                            list.len(),
                            Closure::new(&params, phi).residuals(s).amax()
                        );
                        problems += 1;
                        break;
                    }
                }
            }
        }
    }
    println!("{counts:#?}");
    assert_eq!(problems, 0);
}

#[test]
#[ignore = "slow hostile probe (issue 16 follow-up); run with --ignored"]
fn non_orthogonal_random_against_multistart() {
    let params = RobotParams::non_orthogonal_wrist();
    let mut rng = Rng::new(99);
    let mut problems = 0;
    let mut counts = std::collections::BTreeMap::new();
    for _ in 0..150 {
        let phi = rng.triple(std::f64::consts::PI);
        let result = direct_kinematics(&params, phi, None);
        let ms = multistart(&params, phi, 5, 300);
        let key = match &result {
            Ok(l) => format!("list {} ms {}", l.len(), ms.len()),
            Err(e) => format!("{e}"),
        };
        *counts.entry(key).or_insert(0) += 1;
        if let Ok(list) = &result {
            for s in &ms {
                let near = list
                    .iter()
                    .map(|a| angle_between(&a.r, s))
                    .fold(f64::INFINITY, f64::min);
                if near > 1e-6 {
                    println!("MISSING at {phi:?}: {near:.3e}");
                    problems += 1;
                    break;
                }
            }
        }
    }
    println!("{counts:#?}");
    assert_eq!(problems, 0);
}

/// Issue 16 follow-up: the documentation promises `Continuum` only within about 1e-8 rad of
/// a self-motion, but 3e-5 rad from the self-motion (pi/4, -pi/4, -5 pi/6) of the Agile
/// Wrist, where an independent multi-start solver finds 8 isolated assemblies (residual
/// below 1e-13, pairwise more than 1e-3 rad apart), the reference reports `Continuum`.
#[test]
#[ignore = "issue 16 follow-up: Continuum reported 3e-5 rad from a self-motion, where 8 isolated assemblies exist (documented band: about 1e-8 rad)"]
fn assemblies_3e_5_rad_from_a_self_motion_are_listed() {
    let params = RobotParams::agile_wrist();
    let phi = [0.7854259304342814, -0.7854042599662618, -2.6179842955328234];
    let ms = multistart(&params, phi, 21, 2000);
    let mut min_gap = f64::INFINITY;
    for (i, a) in ms.iter().enumerate() {
        for b in &ms[i + 1..] {
            min_gap = min_gap.min(angle_between(a, b));
        }
    }
    println!(
        "multistart: {} assemblies, closest pair {min_gap:.3e} rad apart",
        ms.len()
    );
    assert!(
        ms.len() <= 8 && min_gap > 1e-3,
        "the multi-start solver found a continuum"
    );
    let found = direct_kinematics(&params, phi, None);
    let list = match found {
        Ok(list) => list,
        Err(e) => panic!(
            "phi10 = {phi:?}: {e} (multistart: {} isolated assemblies)",
            ms.len()
        ),
    };
    assert_eq!(list.len(), ms.len(), "phi10 = {phi:?}");
}
