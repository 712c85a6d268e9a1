//! The batch forms (`agile_wrist::batch`) give the same bits as the scalar generated
//! functions for every state: 10^4 states mixing regular motions, random orientations over the
//! whole sphere (many unreachable or singular, so the validity figures flag errors), exact
//! singular and degenerate inputs and non-finite numbers; every output field is compared bit
//! for bit (NaN against NaN as "both NaN"), over slice lengths and offsets that are not
//! multiples of the lane counts.

mod common;

use agile_wrist::batch::{self, BatchError};
use agile_wrist::generated::row_major;
use agile_wrist::validity::check;
use agile_wrist::{ModelError, PlatformMotion};
use agile_wrist_generated as gen;
use common::random::Rng;

const STATES: usize = 10_000;

/// `(r, w, e)` of `STATES` states.
type States = (Vec<[f64; 9]>, Vec<[f64; 3]>, Vec<[f64; 3]>);

fn states() -> States {
    let mut rng = Rng::new(0xBA7C_41D3_u64);
    let (mut r, mut w, mut e) = (Vec::new(), Vec::new(), Vec::new());
    let identity = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    // Degenerate and non-finite inputs first (the raw functions take anything).
    let special: [([f64; 9], [f64; 3], [f64; 3]); 6] = [
        (identity, [0.0; 3], [0.0; 3]),
        (identity, [-0.0; 3], [-0.0; 3]),
        ([0.0; 9], [1.0; 3], [1.0; 3]),
        ([f64::NAN; 9], [1.0; 3], [1.0; 3]),
        (identity, [f64::INFINITY, 0.0, 0.0], [1.0; 3]),
        (identity, [1e300; 3], [-1e300; 3]),
    ];
    for (a, b, c) in special {
        r.push(a);
        w.push(b);
        e.push(c);
    }
    while r.len() < STATES {
        let motion = match r.len() % 16 {
            // Regular motions near home.
            0 => PlatformMotion::from_euler(rng.triple(0.5), rng.triple(2.0), rng.triple(20.0)),
            // Anywhere on the sphere.
            1 => PlatformMotion {
                r: rng.rotation(),
                w: rng.triple(5.0).into(),
                e: rng.triple(50.0).into(),
            },
            // Arbitrary matrices (not rotations): the reach margins go negative.
            2..=5 => PlatformMotion {
                r: nalgebra::Matrix3::from_fn(|_, _| rng.uniform(-1.0, 1.0)),
                w: rng.triple(5.0).into(),
                e: rng.triple(50.0).into(),
            },
            // On a singularity: bisection of det K (or det Z of leg A) between two Euler
            // angles where it changes sign, to the last bit.
            6 => singular_motion(&mut rng),
            _ => PlatformMotion::from_euler(rng.triple(1.5), rng.triple(2.0), rng.triple(20.0)),
        };
        r.push(row_major(&motion.r));
        w.push(motion.w.into());
        e.push(motion.e.into());
    }
    (r, w, e)
}

/// A motion where det K or det Z of a leg vanishes (to rounding), found by bisection along
/// the segment between two random Euler angle triples whose figure signs differ.
fn singular_motion(rng: &mut Rng) -> PlatformMotion {
    let (w, e) = (rng.triple(2.0), rng.triple(20.0));
    let figure = |a: [f64; 3], which: usize| {
        let m = PlatformMotion::from_euler(a, w, e);
        let v = gen::kinematics(&row_major(&m.r), &w, &e).validity;
        if which == 0 {
            v.det_k
        } else {
            v.det_z[0]
        }
    };
    let mut last = PlatformMotion::from_euler([0.0; 3], w, e);
    for _ in 0..200 {
        let (a, b) = (rng.triple(3.2), rng.triple(3.2));
        let which = (rng.below(2)) as usize;
        let at = |t: f64| [0, 1, 2].map(|i| a[i] + t * (b[i] - a[i]));
        let (mut lo, mut hi) = (0.0, 1.0);
        let f_lo = figure(at(lo), which);
        if f_lo * figure(at(hi), which) >= 0.0 || f_lo.is_nan() {
            continue;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if figure(at(mid), which) * f_lo > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        last = PlatformMotion::from_euler(at(hi), w, e);
        if figure(at(hi), which).abs() < 1e-9 {
            return last;
        }
    }
    last
}

/// Every number of an output, in field order.
trait Fields {
    fn fields(&self) -> Vec<f64>;
}

macro_rules! fields {
    ($($t:ty => [$($f:ident),*] $(+ $v:ident)?;)*) => {$(
        impl Fields for $t {
            fn fields(&self) -> Vec<f64> {
                let mut out: Vec<f64> = Vec::new();
                $(out.extend(self.$f.iter().map(|&x| f64::from(x)));)*
                $(
                    let v = &self.$v;
                    for a in [v.reach, v.rho_sq, v.det_z] {
                        out.extend(a.iter().map(|&x| f64::from(x)));
                    }
                    out.push(f64::from(v.det_k));
                )?
                out
            }
        }
    )*};
}

fields! {
    gen::InverseKinematics => [phi10, phi21, phi32, reach, rho_sq];
    gen::Kinematics => [phi10, phi21, phi32, omega10, omega21, omega32, epsilon10, epsilon21, epsilon32] + validity;
    gen::Dynamics => [tau, power, omega10] + validity;
    gen::f32::InverseKinematics => [phi10, phi21, phi32, reach, rho_sq];
    gen::f32::Kinematics => [phi10, phi21, phi32, omega10, omega21, omega32, epsilon10, epsilon21, epsilon32] + validity;
    gen::f32::Dynamics => [tau, power, omega10] + validity;
}

/// Same bits, or both NaN (the widening to f64 keeps the bits of an f32 apart from NaN
/// payloads, which are not compared).
fn assert_same<T: Fields + std::fmt::Debug>(what: &str, k: usize, batch: &T, scalar: &T) {
    for (i, (a, b)) in batch.fields().iter().zip(scalar.fields()).enumerate() {
        let same = a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        assert!(
            same,
            "{what}: state {k}, number {i}: batch {a:e} ({:#x}) != scalar {b:e} ({:#x})\n\
             batch {batch:?}\nscalar {scalar:?}",
            a.to_bits(),
            b.to_bits()
        );
    }
}

/// Lengths and offsets of the slices checked besides the whole batch: not multiples of 4 or 8.
const PIECES: [(usize, usize); 9] = [
    (0, 0),
    (0, 1),
    (1, 2),
    (3, 3),
    (5, 5),
    (2, 7),
    (7, 9),
    (11, 13),
    (1, 9_997),
];

#[test]
fn f64_batch_forms_give_the_scalar_bits_for_every_state_and_length() {
    let (r, w, e) = states();
    // The mix reaches the error decisions of the validity figures.
    let (mut unreachable, mut singular, mut ok) = (0, 0, 0);
    for k in 0..STATES {
        match check(&gen::kinematics(&r[k], &w[k], &e[k]).validity) {
            Ok(()) => ok += 1,
            Err(ModelError::Unreachable { .. }) => unreachable += 1,
            Err(ModelError::LegSingular { .. } | ModelError::ParallelSingular) => singular += 1,
            Err(_) => {}
        }
    }
    println!("{ok} valid, {unreachable} unreachable, {singular} singular");
    // The example wrist reaches every orientation, and the random mix finds few states within
    // the singularity tolerances: the degenerate inputs above are the flagged ones (see the
    // report of the branch; a denser strategy near the boundaries is still to do).
    assert!(
        ok > 3000 && singular > 0,
        "{ok} valid, {unreachable} unreachable, {singular} singular"
    );

    let mut pieces: Vec<(usize, usize)> = PIECES.to_vec();
    pieces.push((0, STATES));
    for (start, len) in pieces {
        let range = start..start + len;
        let (r, w, e) = (&r[range.clone()], &w[range.clone()], &e[range]);

        let mut ik = vec![gen::InverseKinematics::default(); len];
        batch::inverse_kinematics(r, &mut ik).unwrap();
        let mut kin = vec![gen::Kinematics::default(); len];
        batch::kinematics(r, w, e, &mut kin).unwrap();
        let mut complete = vec![gen::Dynamics::default(); len];
        batch::inverse_dynamics_complete(r, w, e, &mut complete).unwrap();
        let mut simplified = vec![gen::Dynamics::default(); len];
        batch::inverse_dynamics_simplified(r, w, e, &mut simplified).unwrap();
        // The baseline code (no AVX2) and one lane agree too.
        let mut baseline = vec![gen::Dynamics::default(); len];
        gen::inverse_dynamics_complete_batch::<batch::F64x4>(r, w, e, &mut baseline);
        let mut one_lane = vec![gen::Dynamics::default(); len];
        gen::inverse_dynamics_complete_batch::<f64>(r, w, e, &mut one_lane);

        for k in 0..len {
            let at = start + k;
            assert_same(
                "inverse_kinematics",
                at,
                &ik[k],
                &gen::inverse_kinematics(&r[k]),
            );
            assert_same(
                "kinematics",
                at,
                &kin[k],
                &gen::kinematics(&r[k], &w[k], &e[k]),
            );
            let scalar = gen::inverse_dynamics_complete(&r[k], &w[k], &e[k]);
            assert_same("inverse_dynamics_complete", at, &complete[k], &scalar);
            assert_same("complete, baseline", at, &baseline[k], &scalar);
            assert_same("complete, one lane", at, &one_lane[k], &scalar);
            let scalar = gen::inverse_dynamics_simplified(&r[k], &w[k], &e[k]);
            assert_same("inverse_dynamics_simplified", at, &simplified[k], &scalar);
        }
    }
}

#[test]
fn f32_batch_forms_give_the_scalar_bits_for_every_state_and_length() {
    let (r, w, e) = states();
    let single = |v: &[f64]| -> Vec<f32> { v.iter().map(|&x| x as f32).collect() };
    let r: Vec<[f32; 9]> = r.iter().map(|x| single(x).try_into().unwrap()).collect();
    let w: Vec<[f32; 3]> = w.iter().map(|x| single(x).try_into().unwrap()).collect();
    let e: Vec<[f32; 3]> = e.iter().map(|x| single(x).try_into().unwrap()).collect();
    let mut pieces: Vec<(usize, usize)> = PIECES.to_vec();
    pieces.push((0, STATES));
    for (start, len) in pieces {
        let range = start..start + len;
        let (r, w, e) = (&r[range.clone()], &w[range.clone()], &e[range]);
        let mut ik = vec![gen::f32::InverseKinematics::default(); len];
        batch::f32::inverse_kinematics(r, &mut ik).unwrap();
        let mut kin = vec![gen::f32::Kinematics::default(); len];
        batch::f32::kinematics(r, w, e, &mut kin).unwrap();
        let mut complete = vec![gen::f32::Dynamics::default(); len];
        batch::f32::inverse_dynamics_complete(r, w, e, &mut complete).unwrap();
        let mut simplified = vec![gen::f32::Dynamics::default(); len];
        batch::f32::inverse_dynamics_simplified(r, w, e, &mut simplified).unwrap();
        let mut baseline = vec![gen::f32::Dynamics::default(); len];
        gen::f32::inverse_dynamics_complete_batch::<batch::F32x8>(r, w, e, &mut baseline);
        for k in 0..len {
            let at = start + k;
            let (rk, wk, ek) = (&r[k], &w[k], &e[k]);
            assert_same(
                "f32 inverse_kinematics",
                at,
                &ik[k],
                &gen::f32::inverse_kinematics(rk),
            );
            assert_same(
                "f32 kinematics",
                at,
                &kin[k],
                &gen::f32::kinematics(rk, wk, ek),
            );
            let scalar = gen::f32::inverse_dynamics_complete(rk, wk, ek);
            assert_same("f32 inverse_dynamics_complete", at, &complete[k], &scalar);
            assert_same("f32 complete, baseline", at, &baseline[k], &scalar);
            let scalar = gen::f32::inverse_dynamics_simplified(rk, wk, ek);
            assert_same(
                "f32 inverse_dynamics_simplified",
                at,
                &simplified[k],
                &scalar,
            );
        }
    }
}

#[cfg(feature = "rayon")]
#[test]
fn parallel_batches_give_the_same_bits_as_sequential_ones() {
    let (r, w, e) = states();
    for len in [0, 1, 1023, 1025, 3 * batch::PAR_CHUNK + 5, STATES] {
        let (r, w, e) = (&r[..len], &w[..len], &e[..len]);
        let mut seq = vec![gen::Dynamics::default(); len];
        let mut par = vec![gen::Dynamics::default(); len];
        batch::inverse_dynamics_complete(r, w, e, &mut seq).unwrap();
        batch::par_inverse_dynamics_complete(r, w, e, &mut par).unwrap();
        for k in 0..len {
            assert_same("par", k, &par[k], &seq[k]);
        }
        let r32: Vec<[f32; 9]> = r.iter().map(|x| x.map(|v| v as f32)).collect();
        let w32: Vec<[f32; 3]> = w.iter().map(|x| x.map(|v| v as f32)).collect();
        let e32: Vec<[f32; 3]> = e.iter().map(|x| x.map(|v| v as f32)).collect();
        let mut seq = vec![gen::f32::Kinematics::default(); len];
        let mut par = vec![gen::f32::Kinematics::default(); len];
        batch::f32::kinematics(&r32, &w32, &e32, &mut seq).unwrap();
        batch::f32::par_evaluate::<gen::f32::KinematicsBatch>((&r32, &w32, &e32), &mut par)
            .unwrap();
        for k in 0..len {
            assert_same("f32 par", k, &par[k], &seq[k]);
        }
    }
}

#[test]
fn mismatched_lengths_are_typed_errors_and_write_nothing() {
    let r = [[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 5];
    let (w, e) = ([[0.1; 3]; 5], [[0.2; 3]; 5]);
    let mut out = [gen::Dynamics::default(); 5];
    let mismatch = |input, len, expected| BatchError::LengthMismatch {
        input,
        len,
        expected,
    };
    assert_eq!(
        batch::inverse_dynamics_complete(&r[..4], &w, &e, &mut out),
        Err(mismatch("r", 4, 5))
    );
    assert_eq!(
        batch::inverse_dynamics_simplified(&r, &w, &e[..3], &mut out),
        Err(mismatch("e", 3, 5))
    );
    assert_eq!(
        batch::kinematics(&r, &w, &e, &mut [gen::Kinematics::default(); 6]),
        Err(mismatch("r", 5, 6))
    );
    assert!(out.iter().all(|o| *o == gen::Dynamics::default()));
    let r32 = [[0.0f32; 9]; 2];
    assert_eq!(
        batch::f32::inverse_kinematics(&r32, &mut [gen::f32::InverseKinematics::default(); 1]),
        Err(mismatch("r", 2, 1))
    );
    // Empty batches are fine.
    batch::inverse_dynamics_complete(&[], &[], &[], &mut []).unwrap();
}
