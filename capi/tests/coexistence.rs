//! The two C stories in one program: the C backend's code for the example robot
//! (`agile_wrist_codegen::generate_c`, default prefix `awm_`, and an `f32` variant with prefix
//! `awf_`) and the C ABI over the Rust code (`agile_wrist.h`, `agile_wrist_f32.h`, the no_std
//! static library, prefix `aw_`) are included and linked together, compiled with
//! `-std=c99 -Wall -Wextra -Werror -pedantic -Wdouble-promotion -Wconversion -Wshadow`.
//!
//! The program computes the kinematics with both at seeded rotations (bit-identical: the same
//! operations) and decides the validity of seeded figures near every boundary (reach, the
//! rho/|D| leg singularity, |det Z|, the parallel singularity, NaN and infinities) with the
//! four C decision functions (`awm_validity_status`, `awf_validity_status`,
//! `aw_validity_status`, `aw_f32_validity_status`); every status must be the one of
//! `agile_wrist::validity::check` in Rust, over the same figures (for the `float` functions,
//! the figures rounded to `f32` and widened back).
//!
//! Without a C compiler (`$CC`, else `cc`) the test fails when `CI=true` and is skipped with a
//! message otherwise.

use std::fmt::Write as _;
use std::process::Command;

use agile_wrist::params::validity::{
    LEG_SINGULARITY_TOLERANCE, PARALLEL_SINGULARITY_TOLERANCE, STATUS_LEG_SINGULAR, STATUS_OK,
    STATUS_PARALLEL_SINGULAR, STATUS_UNREACHABLE,
};
use agile_wrist::validity::{check, Validity};
use agile_wrist::ModelError;
use agile_wrist_codegen::{generate_c, COptions, CPrefix, Precision, RobotParams};

mod common;
use common::{build_staticlib, compiler, workspace_root};

const WARNINGS: [&str; 8] = [
    "-std=c99",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic",
    "-Wdouble-promotion",
    "-Wconversion",
    "-Wshadow",
];

/// splitmix64: a seeded stream of numbers, the same on every machine.
struct Seeded(u64);

impl Seeded {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn pick<T: Copy>(&mut self, menu: &[T]) -> T {
        menu[(self.next() % menu.len() as u64) as usize]
    }
}

/// `x` moved by `steps` ulps (towards +inf for positive steps).
fn ulps(x: f64, steps: i32) -> f64 {
    let mut y = x;
    for _ in 0..steps.unsigned_abs() {
        y = if steps > 0 {
            y.next_up()
        } else {
            y.next_down()
        };
    }
    y
}

/// Seeded validity figures, each field picked from values at and next to the boundary of its
/// check (the thresholds exactly, one and two ulps either side, signed zeros, subnormals),
/// regular values, NaN and infinities; det K sometimes set so that the product
/// det K det Z_A det Z_B det Z_C lands on the parallel tolerance.
fn figures(n: usize) -> Vec<Validity> {
    let tol = LEG_SINGULARITY_TOLERANCE;
    let tol_sq = tol * tol;
    let mut rng = Seeded(0x0a91_1e00_c570_0015);
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let mut reach = [0.0; 3];
        let mut rho_sq = [0.0; 3];
        let mut det_z = [0.0; 3];
        for i in 0..3 {
            let step = rng.pick(&[-2, -1, 0, 1, 2]);
            let regular = 0.05 + rng.unit();
            // Most legs regular, so that the later checks are reached too.
            let leg_case = rng.pick(&[0, 0, 0, 0, 1, 2, 3, 4, 5]);
            (reach[i], rho_sq[i]) = match leg_case {
                0 => (0.5 * regular, regular),
                // reach near 0 (unreachable at < 0, signed zeros, subnormals).
                1 => (
                    rng.pick(&[0.0, -0.0, 5e-324, -5e-324, 1e-300, -1e-300, ulps(0.0, step)]),
                    regular,
                ),
                // rho^2 near tol^2 with D^2 = rho^2 - reach near tol^2 too.
                2 => {
                    let rho = ulps(tol_sq, step);
                    (rho - ulps(tol_sq, rng.pick(&[-2, -1, 0, 1, 2])), rho)
                }
                // rho^2 tiny, reach below or above zero.
                3 => (
                    rng.pick(&[-tol_sq, -0.5 * tol_sq, 0.0, 0.5 * tol_sq]),
                    rng.pick(&[0.0, 0.5 * tol_sq, ulps(tol_sq, step)]),
                ),
                4 => (
                    rng.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.5]),
                    rng.pick(&[f64::NAN, f64::INFINITY, 1.0, 0.0]),
                ),
                _ => (rng.unit() - 0.5, rng.unit()),
            };
            let sign = rng.pick(&[1.0, -1.0]);
            det_z[i] = match rng.pick(&[0, 0, 0, 1, 2, 3]) {
                0 => sign * (0.05 + rng.unit()),
                1 => sign * ulps(tol, step),
                2 => rng.pick(&[0.0, -0.0, f64::NAN, f64::INFINITY, 5e-324]),
                _ => sign * tol * (0.5 + rng.unit()),
            };
        }
        let product = det_z[0] * det_z[1] * det_z[2];
        let det_k = match rng.pick(&[0, 1, 1, 1, 2, 3]) {
            0 => rng.unit() * 4.0 - 2.0,
            1 => ulps(
                PARALLEL_SINGULARITY_TOLERANCE / product,
                rng.pick(&[-2, -1, 0, 1, 2]),
            ),
            2 => rng.pick(&[0.0, -0.0, f64::NAN, f64::INFINITY, 1e300]),
            _ => -PARALLEL_SINGULARITY_TOLERANCE / product,
        };
        out.push(Validity {
            reach,
            rho_sq,
            det_z,
            det_k,
        });
    }
    out
}

/// The status of `agile_wrist::validity::check`, in the codes of the C functions.
fn rust_status(v: &Validity) -> i32 {
    match check(v) {
        Ok(()) => STATUS_OK,
        Err(ModelError::Unreachable { leg }) => STATUS_UNREACHABLE[leg.index()],
        Err(ModelError::LegSingular { leg }) => STATUS_LEG_SINGULAR[leg.index()],
        Err(ModelError::ParallelSingular) => STATUS_PARALLEL_SINGULAR,
        Err(other) => panic!("check returned {other:?}"),
    }
}

/// The figures rounded to `f32` and widened back: what the `float` functions decide on.
fn through_f32(v: &Validity) -> Validity {
    let r = |x: f64| f64::from(x as f32);
    Validity {
        reach: v.reach.map(r),
        rho_sq: v.rho_sq.map(r),
        det_z: v.det_z.map(r),
        det_k: r(v.det_k),
    }
}

/// A rotation about a seeded axis by a seeded angle (Rodrigues), row-major.
fn rotation(rng: &mut Seeded) -> [f64; 9] {
    let (u, v) = (rng.unit() * 2.0 - 1.0, rng.unit() * std::f64::consts::TAU);
    let s = (1.0 - u * u).sqrt();
    let (x, y, z) = (s * v.cos(), s * v.sin(), u);
    let angle = rng.unit() * 1.2;
    let (c, sn) = (angle.cos(), angle.sin());
    let t = 1.0 - c;
    [
        t * x * x + c,
        t * x * y - sn * z,
        t * x * z + sn * y,
        t * x * y + sn * z,
        t * y * y + c,
        t * y * z - sn * x,
        t * x * z - sn * y,
        t * y * z + sn * x,
        t * z * z + c,
    ]
}

const PROGRAM: &str = r#"#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "awm_model.h"
#include "awf_model.h"
#include "agile_wrist.h"
#include "agile_wrist_f32.h"

static double next(char **cursor)
{
    return strtod(*cursor, cursor);
}

int main(void)
{
    char line[4096];
    while (fgets(line, sizeof line, stdin) != NULL) {
        char *cursor = line + 1;
        int i;
        if (line[0] == 'K') {
            double r[9], w[3], e[3];
            awm_Kinematics generated;
            aw_Kinematics capi;
            int32_t s;
            for (i = 0; i < 9; i++) r[i] = next(&cursor);
            for (i = 0; i < 3; i++) w[i] = next(&cursor);
            for (i = 0; i < 3; i++) e[i] = next(&cursor);
            awm_kinematics(r, w, e, &generated);
            /* ISO C before C23 does not add const to a pointer to an array implicitly. */
            s = aw_kinematics((const double (*)[9])&r, (const double (*)[3])&w,
                              (const double (*)[3])&e, &capi);
            printf("%d %d %d %d %.17g %.17g\n", (int)s,
                   memcmp(&generated, &capi, sizeof capi) == 0 && sizeof generated == sizeof capi,
                   awm_validity_status(&generated.validity),
                   (int)aw_validity_status(&capi.validity), generated.omega10[0],
                   capi.omega10[0]);
        } else if (line[0] == 'V') {
            awm_Validity g;
            awf_Validity gf;
            aw_Validity c;
            aw_f32_Validity cf;
            for (i = 0; i < 3; i++) g.reach[i] = next(&cursor);
            for (i = 0; i < 3; i++) g.rho_sq[i] = next(&cursor);
            for (i = 0; i < 3; i++) g.det_z[i] = next(&cursor);
            g.det_k = next(&cursor);
            for (i = 0; i < 3; i++) {
                gf.reach[i] = (float)g.reach[i];
                gf.rho_sq[i] = (float)g.rho_sq[i];
                gf.det_z[i] = (float)g.det_z[i];
            }
            gf.det_k = (float)g.det_k;
            memcpy(&c, &g, sizeof c);
            memcpy(&cf, &gf, sizeof cf);
            printf("%d %d %d %d\n", awm_validity_status(&g), awf_validity_status(&gf),
                   (int)aw_validity_status(&c), (int)aw_f32_validity_status(&cf));
        }
    }
    printf("%d\n", (int)aw_validity_status(NULL));
    return 0;
}
"#;

#[test]
fn both_c_stories_link_into_one_program_and_decide_validity_as_the_runtime() {
    let Some(cc) = compiler() else { return };
    let lib = build_staticlib();
    let dir = tempfile::tempdir().expect("temporary folder");
    let params = RobotParams::agile_wrist();
    let default = COptions::default();
    assert_eq!(default.prefix.as_str(), "awm_");
    let f32_options = COptions {
        precision: Precision::F32,
        prefix: CPrefix::new("awf_").expect("a prefix"),
        ..COptions::default()
    };
    let mut sources = vec![dir.path().join("main.c")];
    for options in [&default, &f32_options] {
        let (h, c) = generate_c(&params, options).expect("the example robot is valid");
        std::fs::write(dir.path().join(options.header_name()), h).expect("write header");
        std::fs::write(dir.path().join(options.source_name()), c).expect("write source");
        sources.push(dir.path().join(options.source_name()));
    }
    std::fs::write(dir.path().join("main.c"), PROGRAM).expect("write program");
    let exe = dir.path().join("main");
    let out = Command::new(&cc)
        .args(WARNINGS)
        .arg("-O2")
        .arg("-I")
        .arg(dir.path())
        .arg("-I")
        .arg(workspace_root().join("capi").join("include"))
        .args(&sources)
        .arg(&lib)
        .arg("-lm")
        // As in c_program.rs: drops the host `core`'s unused reference to
        // `rust_eh_personality`.
        .arg("-Wl,--gc-sections")
        .arg("-o")
        .arg(&exe)
        .output()
        .expect("run the C compiler");
    assert!(
        out.status.success(),
        "the program including both headers does not build:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );

    let mut rng = Seeded(0xc0e8_1575);
    let rotations: Vec<[f64; 9]> = (0..50).map(|_| rotation(&mut rng)).collect();
    let states = figures(20_000);
    let mut input = String::new();
    for r in &rotations {
        input.push('K');
        for x in r.iter().chain(&[0.3, -0.2, 0.5, 1.0, 0.5, -2.0]) {
            let _ = write!(input, " {x:e}");
        }
        input.push('\n');
    }
    for v in &states {
        input.push('V');
        for x in v
            .reach
            .iter()
            .chain(&v.rho_sq)
            .chain(&v.det_z)
            .chain(&[v.det_k])
        {
            let _ = write!(input, " {x:e}");
        }
        input.push('\n');
    }
    let input_path = dir.path().join("input.txt");
    std::fs::write(&input_path, &input).expect("write input");
    let run = Command::new(&exe)
        .stdin(std::fs::File::open(&input_path).expect("open input"))
        .output()
        .expect("run the program");
    assert!(run.status.success(), "the program failed: {run:?}");
    let text = String::from_utf8(run.stdout).expect("text");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), rotations.len() + states.len() + 1);

    for (r, line) in rotations.iter().zip(&lines) {
        let f: Vec<&str> = line.split(' ').collect();
        assert_eq!(
            &f[..4],
            ["0", "1", "0", "0"],
            "R = {r:?}: status, bit-identical, awm and aw decisions: {line}"
        );
    }
    let mut seen = std::collections::BTreeMap::new();
    for (v, line) in states.iter().zip(&lines[rotations.len()..]) {
        let got: Vec<i32> = line
            .split(' ')
            .map(|s| s.parse().expect("a status"))
            .collect();
        let want = rust_status(v);
        let want_f32 = rust_status(&through_f32(v));
        assert_eq!(
            got,
            [want, want_f32, want, want_f32],
            "figures {v:?} (in f32 {:?}): C awm, awf, aw, aw_f32 vs Rust",
            through_f32(v)
        );
        *seen.entry(want).or_insert(0usize) += 1;
    }
    // Every status occurs, each often enough to sit on its boundary.
    let codes: Vec<i32> = std::iter::once(STATUS_OK)
        .chain(STATUS_UNREACHABLE)
        .chain(STATUS_LEG_SINGULAR)
        .chain([STATUS_PARALLEL_SINGULAR])
        .collect();
    for code in codes {
        assert!(
            seen.get(&code).copied().unwrap_or(0) >= 100,
            "status {code} decided {:?} times of {}: {seen:?}",
            seen.get(&code),
            states.len()
        );
    }
    assert_eq!(lines.last(), Some(&"1"), "aw_validity_status(NULL)");
}
