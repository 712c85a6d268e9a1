//! The branch-free `atan2` of the generated code (docs/model.md section 13) against the
//! platform's `atan2` over the whole plane: random points over every binade of both
//! coordinates, the unit square where the model's angles live, both sides of the octant
//! swap (|y| = |x|), the axes, signed zeros, subnormals, infinities, NaN and the -pi/pi seam.
//!
//! The bound is the one the generator states ([`MAX_ULP_F64`], [`MAX_ULP_F32`]); the worst
//! case found is printed (`cargo test -p agile-wrist-conformance --test atan2 -- --nocapture`).

use agile_wrist_codegen::emit::atan2::{MAX_ULP_F32, MAX_ULP_F64};
use agile_wrist_generated::atan2;
use agile_wrist_generated::f32::atan2 as atan2_f32;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// Distance in ulp between two finite numbers of the same sign (the order of the bit
/// patterns, which is that of the values within one sign).
fn ulp_distance_f64(a: f64, b: f64) -> u64 {
    let key = |x: f64| {
        let bits = x.to_bits() as i64;
        if bits < 0 {
            -(bits & i64::MAX)
        } else {
            bits
        }
    };
    key(a).abs_diff(key(b))
}

fn ulp_distance_f32(a: f32, b: f32) -> u64 {
    let key = |x: f32| {
        let bits = x.to_bits() as i32;
        i64::from(if bits < 0 { -(bits & i32::MAX) } else { bits })
    };
    key(a).abs_diff(key(b))
}

/// A number of any binade (subnormals included), random sign.
fn any_f64(rng: &mut StdRng) -> f64 {
    let exponent: i32 = rng.random_range(-1074..1024);
    let mantissa: f64 = rng.random_range(1.0..2.0);
    let x = mantissa * 2f64.powi(exponent.max(-1022)) * 2f64.powi((exponent + 1022).min(0));
    if rng.random_bool(0.5) {
        -x
    } else {
        x
    }
}

fn any_f32(rng: &mut StdRng) -> f32 {
    let exponent: i32 = rng.random_range(-149..128);
    let mantissa: f32 = rng.random_range(1.0..2.0);
    let x = mantissa * 2f32.powi(exponent.max(-126)) * 2f32.powi((exponent + 126).min(0));
    if rng.random_bool(0.5) {
        -x
    } else {
        x
    }
}

/// The worst distance in ulp and the point `(y, x)` where it was found.
type Worst<T> = (u64, (T, T));

/// Worst distance from the platform over `points`, with the point; the sign of every result
/// (zeros included) must be the platform's, and NaN must meet NaN.
fn worst_f64(points: impl IntoIterator<Item = (f64, f64)>) -> Worst<f64> {
    let mut worst = (0, (0.0, 0.0));
    for (y, x) in points {
        let (ours, platform) = (atan2(y, x), y.atan2(x));
        if platform.is_nan() {
            assert!(
                ours.is_nan(),
                "atan2({y:e}, {x:e}) = {ours:e}, platform NaN"
            );
            continue;
        }
        assert_eq!(
            ours.is_sign_negative(),
            platform.is_sign_negative(),
            "sign of atan2({y:e}, {x:e}): {ours:e} against the platform's {platform:e}"
        );
        let d = ulp_distance_f64(ours, platform);
        if d > worst.0 {
            worst = (d, (y, x));
        }
    }
    worst
}

/// As [`worst_f64`] for the f32 function, against the f64 platform atan2 rounded to f32.
fn worst_f32(points: impl IntoIterator<Item = (f32, f32)>) -> Worst<f32> {
    let mut worst = (0, (0.0, 0.0));
    for (y, x) in points {
        let ours = atan2_f32(y, x);
        let reference = f64::from(y).atan2(f64::from(x)) as f32;
        if reference.is_nan() {
            assert!(
                ours.is_nan(),
                "atan2({y:e}, {x:e}) = {ours:e}, platform NaN"
            );
            continue;
        }
        assert_eq!(
            ours.is_sign_negative(),
            reference.is_sign_negative(),
            "sign of atan2({y:e}, {x:e}): {ours:e} against {reference:e}"
        );
        let d = ulp_distance_f32(ours, reference);
        if d > worst.0 {
            worst = (d, (y, x));
        }
    }
    worst
}

/// Special values: signed zeros, the smallest subnormal, the smallest normal, 1, the largest
/// finite number, infinities and NaN.
const SPECIAL_F64: [f64; 13] = [
    0.0,
    -0.0,
    5e-324,
    -5e-324,
    f64::MIN_POSITIVE,
    -f64::MIN_POSITIVE,
    1.0,
    -1.0,
    f64::MAX,
    -f64::MAX,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
];

#[test]
fn zeros_axes_infinities_and_the_seam_are_exactly_the_platforms() {
    let mut rng = StdRng::seed_from_u64(0xa7a2);
    let mut specials = SPECIAL_F64.to_vec();
    specials.extend((0..50).map(|_| any_f64(&mut rng)));
    for &y in &specials {
        for &x in &specials {
            let exact = y == 0.0 || x == 0.0 || y.is_infinite() != x.is_infinite() || x == y;
            if !exact || x.is_nan() || y.is_nan() {
                continue;
            }
            let (ours, platform) = (atan2(y, x), y.atan2(x));
            // atan2(y, y) is pi/4 or -3pi/4 rounded, which the polynomial meets within its bound.
            if x == y && x != 0.0 {
                assert!(
                    ulp_distance_f64(ours, platform) <= MAX_ULP_F64,
                    "atan2({y:e}, {x:e})"
                );
                continue;
            }
            assert_eq!(
                ours.to_bits(),
                platform.to_bits(),
                "atan2({y:e}, {x:e}) = {ours:e}, platform {platform:e}"
            );
        }
    }
    // The seam: -pi exactly for y = -0 and for y negative below half an ulp of pi.
    assert_eq!(atan2(-0.0, -1.0), -core::f64::consts::PI);
    assert_eq!(atan2(-1e-300, -1.0), -core::f64::consts::PI);
    assert_eq!(atan2(0.0, -1.0), core::f64::consts::PI);
    assert_eq!(atan2_f32(-0.0, -1.0), -core::f32::consts::PI);
    assert_eq!(atan2_f32(0.0, -1.0), core::f32::consts::PI);
}

#[test]
fn nan_in_nan_out() {
    for v in SPECIAL_F64 {
        assert!(
            atan2(f64::NAN, v).is_nan() && atan2(v, f64::NAN).is_nan(),
            "{v:e}"
        );
        let v = v as f32;
        assert!(
            atan2_f32(f32::NAN, v).is_nan() && atan2_f32(v, f32::NAN).is_nan(),
            "{v:e}"
        );
    }
}

#[test]
fn f64_within_the_stated_ulp_over_the_plane() {
    let mut rng = StdRng::seed_from_u64(0xa7a2_0064);
    let n = 400_000;
    let mut cases: Vec<(&str, Worst<f64>)> = Vec::new();
    cases.push((
        "every binade",
        worst_f64((0..n).map(|_| (any_f64(&mut rng), any_f64(&mut rng)))),
    ));
    cases.push((
        "unit square",
        worst_f64((0..n).map(|_| (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)))),
    ));
    cases.push((
        "|y| = |x| within 64 ulp",
        worst_f64((0..n).map(|_| {
            let x: f64 = any_f64(&mut rng);
            let k: i64 = rng.random_range(-64..=64);
            let y = f64::from_bits(x.abs().to_bits().wrapping_add_signed(k));
            (if rng.random_bool(0.5) { -y } else { y }, x)
        })),
    ));
    cases.push((
        "near the seam",
        worst_f64((0..n).map(|_| {
            let y = rng.random_range(-1e-3..1e-3) * 2f64.powi(rng.random_range(-60..0));
            (y, -rng.random_range(0.5..2.0))
        })),
    ));
    cases.push((
        "axes",
        worst_f64((0..n).flat_map(|_| {
            let v = any_f64(&mut rng);
            [(v, 0.0), (v, -0.0), (0.0, v), (-0.0, v)]
        })),
    ));
    for (what, (ulp, (y, x))) in &cases {
        println!("f64 {what}: worst {ulp} ulp at atan2({y:e}, {x:e})");
        assert!(
            *ulp <= MAX_ULP_F64,
            "f64 {what}: {ulp} ulp at atan2({y:e}, {x:e}) = {:e}, platform {:e}",
            atan2(*y, *x),
            y.atan2(*x)
        );
    }
}

#[test]
fn f32_within_the_stated_ulp_over_the_plane() {
    let mut rng = StdRng::seed_from_u64(0xa7a2_0032);
    let n = 400_000;
    let mut cases: Vec<(&str, Worst<f32>)> = Vec::new();
    cases.push((
        "every binade",
        worst_f32((0..n).map(|_| (any_f32(&mut rng), any_f32(&mut rng)))),
    ));
    cases.push((
        "unit square",
        worst_f32((0..n).map(|_| (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)))),
    ));
    cases.push((
        "|y| = |x| within 64 ulp",
        worst_f32((0..n).map(|_| {
            let x: f32 = any_f32(&mut rng);
            let k: i32 = rng.random_range(-64..=64);
            let y = f32::from_bits(x.abs().to_bits().wrapping_add_signed(k));
            (if rng.random_bool(0.5) { -y } else { y }, x)
        })),
    ));
    cases.push((
        "axes and specials",
        worst_f32(
            SPECIAL_F64
                .iter()
                .flat_map(|&y| SPECIAL_F64.iter().map(move |&x| (y as f32, x as f32))),
        ),
    ));
    for (what, (ulp, (y, x))) in &cases {
        println!("f32 {what}: worst {ulp} ulp at atan2({y:e}, {x:e})");
        assert!(
            *ulp <= MAX_ULP_F32,
            "f32 {what}: {ulp} ulp at atan2({y:e}, {x:e}) = {:e}",
            atan2_f32(*y, *x)
        );
    }
}
