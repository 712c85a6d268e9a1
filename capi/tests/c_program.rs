//! Builds the no_std static library (`--profile capi --no-default-features --features
//! panic-handler,f32`, what firmware links), compiles a C99 program against both checked-in
//! headers with `-Wall -Wextra -Werror -pedantic`, links it with nothing but the library, calls
//! every exported function in both precisions at a few states (and `atan2` over zeros, axes,
//! the seam, infinities and NaN) and checks that the results are bit-identical to the generated
//! Rust code's (the same code: `sqrt` is correctly rounded in both backends and `atan2` is the
//! generated one), and the null-pointer handling of every argument of every entry point
//! (status 1, output untouched).
//!
//! Without a C compiler (`$CC`, else `cc`) the test fails when `CI=true` and is skipped with a
//! message otherwise.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::process::Command;

use agile_wrist_generated as gen;
use agile_wrist_generated::f32 as gen32;

mod common;
use common::{build_staticlib, compiler, workspace_root};

/// One state: R (row-major), w \[rad/s\], e \[rad/s^2\], and the tracker's inputs (the actuated
/// angles at R and a guess near R).
struct State {
    r: [f64; 9],
    w: [f64; 3],
    e: [f64; 3],
    phi10: [f64; 3],
    r_guess: [f64; 9],
}

/// The rotation by `angle` \[rad\] about the unit vector along `axis`, row-major.
fn rotation(axis: [f64; 3], angle: f64) -> [f64; 9] {
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let [x, y, z] = axis.map(|a| a / n);
    let (s, c) = angle.sin_cos();
    let v = 1.0 - c;
    [
        c + x * x * v,
        x * y * v - z * s,
        x * z * v + y * s,
        y * x * v + z * s,
        c + y * y * v,
        y * z * v - x * s,
        z * x * v - y * s,
        z * y * v + x * s,
        c + z * z * v,
    ]
}

fn states() -> Vec<State> {
    [
        ([0.2, 0.5, 1.0], 0.35, [0.3, -0.2, 0.5], [2.0, 1.0, -3.0]),
        ([1.0, 0.0, 0.0], 0.0, [0.0, 0.0, 1.5], [0.0, 0.0, 0.0]),
        ([1.0, 2.0, -1.0], 0.6, [-0.4, 0.1, 0.2], [0.5, -1.5, 1.0]),
    ]
    .into_iter()
    .map(|(axis, angle, w, e)| {
        let r = rotation(axis, angle);
        State {
            r,
            w,
            e,
            phi10: gen::inverse_kinematics(&r).phi10,
            r_guess: rotation(axis, angle - 0.02),
        }
    })
    .collect()
}

/// Appends numbers to a flat list, widened to `f64` (exact for `f32`).
trait Flat {
    fn push_to(&self, out: &mut Vec<f64>);
}

impl Flat for f64 {
    fn push_to(&self, out: &mut Vec<f64>) {
        out.push(*self);
    }
}

impl Flat for f32 {
    fn push_to(&self, out: &mut Vec<f64>) {
        out.push(f64::from(*self));
    }
}

impl<T: Flat, const N: usize> Flat for [T; N] {
    fn push_to(&self, out: &mut Vec<f64>) {
        for x in self {
            x.push_to(out);
        }
    }
}

/// The C field paths of an output, the number of values of each, and the values in that
/// order.
macro_rules! flat {
    ($x:expr; $($($f:ident).+),+) => {{
        let x = $x;
        let mut values = Vec::new();
        let mut lengths = Vec::new();
        $(
            let before = values.len();
            Flat::push_to(&x.$($f).+, &mut values);
            lengths.push(values.len() - before);
        )+
        (vec![$(stringify!($($f).+).replace(' ', "")),+], lengths, values)
    }};
}

/// Every field of every output type (the same names in both precisions).
macro_rules! fields {
    (InverseKinematics, $x:expr) => { flat!($x; phi10, phi21, phi32, reach, rho_sq) };
    (Kinematics, $x:expr) => {
        flat!($x; phi10, phi21, phi32, omega10, omega21, omega32, epsilon10, epsilon21,
            epsilon32, validity.reach, validity.rho_sq, validity.det_z, validity.det_k)
    };
    (Dynamics, $x:expr) => {
        flat!($x; tau, power, omega10, validity.reach, validity.rho_sq, validity.det_z,
            validity.det_k)
    };
    (VelocityMap, $x:expr) => {
        flat!($x; k_matrix, k_inverse, singular_values, inverse_condition, validity.reach,
            validity.rho_sq, validity.det_z, validity.det_k)
    };
    (MassMatrix, $x:expr) => {
        flat!($x; m, h, k_matrix, validity.reach, validity.rho_sq, validity.det_z,
            validity.det_k)
    };
    (Tracking, $x:expr) => { flat!($x; r, residual, correction, det_j, phi10_range) };
}

/// One call of the C program: the entry point, the names of its input arrays, its output
/// type, and what the Rust code gives (field paths, their lengths, the values).
struct Call {
    name: &'static str,
    args: &'static [&'static str],
    ty: &'static str,
    fields: Vec<String>,
    lengths: Vec<usize>,
    expected: Vec<f64>,
}

/// Every entry point of the generated module `$g` at the arrays `$s` (of its precision).
macro_rules! calls {
    ($g:ident, $s:expr) => {{
        let (r, w, e, phi10, r_guess) = $s;
        macro_rules! call {
            ($name:ident, $args:expr, $ty:ident, $value:expr) => {{
                let (fields, lengths, expected) = fields!($ty, $value);
                Call {
                    name: stringify!($name),
                    args: $args,
                    ty: stringify!($ty),
                    fields,
                    lengths,
                    expected,
                }
            }};
        }
        vec![
            call!(
                inverse_kinematics,
                &["r"],
                InverseKinematics,
                $g::inverse_kinematics(r)
            ),
            call!(
                kinematics,
                &["r", "w", "e"],
                Kinematics,
                $g::kinematics(r, w, e)
            ),
            call!(
                inverse_dynamics_complete,
                &["r", "w", "e"],
                Dynamics,
                $g::inverse_dynamics_complete(r, w, e)
            ),
            call!(
                inverse_dynamics_simplified,
                &["r", "w", "e"],
                Dynamics,
                $g::inverse_dynamics_simplified(r, w, e)
            ),
            call!(jacobian, &["r"], VelocityMap, $g::jacobian(r)),
            call!(
                mass_matrix_complete,
                &["r", "w"],
                MassMatrix,
                $g::mass_matrix_complete(r, w)
            ),
            call!(
                mass_matrix_simplified,
                &["r", "w"],
                MassMatrix,
                $g::mass_matrix_simplified(r, w)
            ),
            call!(
                direct_kinematics_track,
                &["phi10", "r_guess"],
                Tracking,
                $g::direct_kinematics_track(phi10, r_guess)
            ),
        ]
    }};
}

/// One precision of the C ABI: C type, function and type prefix, and the suffix of its literals.
struct Precision {
    label: &'static str,
    real: &'static str,
    prefix: &'static str,
    literal_suffix: &'static str,
}

const F64: Precision = Precision {
    label: "f64",
    real: "double",
    prefix: "aw_",
    literal_suffix: "",
};
const F32: Precision = Precision {
    label: "f32",
    real: "float",
    prefix: "aw_f32_",
    literal_suffix: "f",
};

/// `const <real> <name><state>[n] = {...};` with every number exactly (shortest round-trip
/// decimal, with `f` for `float` so that the compiler rounds once).
fn c_array(p: &Precision, name: &str, state: usize, values: &[String]) -> String {
    let items: Vec<String> = values
        .iter()
        .map(|x| format!("{x}{}", p.literal_suffix))
        .collect();
    format!(
        "    const {} {name}{state}[{}] = {{{}}};\n",
        p.real,
        values.len(),
        items.join(", ")
    )
}

/// The C statements of one call at one state: every argument null in turn, each time into an
/// output filled with a byte pattern (status, and whether the output changed), then the call
/// itself and every field of its output, one line each:
/// `null <label> <argument> <status> <changed>` and `value <label> <status> <numbers>`.
fn c_call(p: &Precision, call: &Call, state: usize) -> String {
    let label = format!("{} {} {state}", p.label, call.name);
    let mut args: Vec<String> = call.args.iter().map(|a| format!("&{a}{state}")).collect();
    args.push("&out".into());
    let mut c = format!(
        "    {{\n        {prefix}{ty} out, before;\n        int s;\n        \
         memset(&before, 0x5a, sizeof before);\n",
        prefix = p.prefix,
        ty = call.ty
    );
    for i in 0..args.len() {
        let mut with_null = args.clone();
        with_null[i] = "NULL".into();
        let _ = writeln!(
            c,
            "        memcpy(&out, &before, sizeof out);\n        s = {}{}({});\n        \
             printf(\"null {label} {i} %d %d\\n\", s, memcmp(&out, &before, sizeof out) != 0);",
            p.prefix,
            call.name,
            with_null.join(", ")
        );
    }
    let _ = writeln!(
        c,
        "        s = {}{}({});\n        printf(\"value {label} %d\", s);",
        p.prefix,
        call.name,
        args.join(", ")
    );
    for field in &call.fields {
        let _ = writeln!(
            c,
            "        print_{real}((const {real} *)&out.{field}, \
             sizeof out.{field} / sizeof({real}));",
            real = p.real
        );
    }
    c.push_str("        printf(\"\\n\");\n    }\n");
    c
}

/// Arguments of `atan2` in `f64`: every pair of zeros of both signs, the axes, the -pi/pi
/// seam, subnormal, huge, infinite and NaN numbers, as bits `(y, x)`.
fn atan2_points_f64() -> Vec<(u64, u64)> {
    let values = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        -3.0,
        1e-300,
        -1e300,
        5e-324,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ];
    let mut points = Vec::new();
    for y in values {
        for x in values {
            points.push((y.to_bits(), x.to_bits()));
        }
    }
    points
}

/// The same in `f32`, as bits widened to `u64`.
fn atan2_points_f32() -> Vec<(u64, u64)> {
    let values = [
        0.0f32,
        -0.0,
        1.0,
        -1.0,
        0.5,
        -3.0,
        1e-38,
        -1e38,
        1e-45,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
    ];
    let mut points = Vec::new();
    for y in values {
        for x in values {
            points.push((u64::from(y.to_bits()), u64::from(x.to_bits())));
        }
    }
    points
}

/// The C statements that call `<prefix>atan2` at every point (given as bits, so that zeros,
/// infinities and NaN need no literals) and print `atan2 <label> <index> <bits of the result>`.
fn c_atan2(label: &str, real: &str, prefix: &str, bits: u32, points: &[(u64, u64)]) -> String {
    let hex = |v: &mut dyn Iterator<Item = u64>| -> String {
        v.map(|b| format!("UINT{bits}_C(0x{b:x})"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let n = points.len();
    format!(
        "    {{\n        static const uint{bits}_t y_bits[{n}] = {{{}}};\n        \
         static const uint{bits}_t x_bits[{n}] = {{{}}};\n        size_t i;\n        \
         for (i = 0; i < {n}; i++) {{\n            {real} y, x, a;\n            \
         uint{bits}_t b;\n            memcpy(&y, &y_bits[i], sizeof y);\n            \
         memcpy(&x, &x_bits[i], sizeof x);\n            a = {prefix}atan2(y, x);\n            \
         memcpy(&b, &a, sizeof b);\n            \
         printf(\"atan2 {label} %lu %\" PRIx{bits} \"\\n\", (unsigned long)i, b);\n        \
         }}\n    }}\n",
        hex(&mut points.iter().map(|p| p.0)),
        hex(&mut points.iter().map(|p| p.1)),
    )
}

/// Whether `<label>atan2` gave `got` (bits) at point `i`: the bits of the Rust function's
/// result, or any NaN where it gives NaN.
fn atan2_agrees(label: &str, i: usize, got: u64) -> bool {
    if label == "f64" {
        let (y, x) = atan2_points_f64()[i];
        let want = gen::atan2(f64::from_bits(y), f64::from_bits(x));
        got == want.to_bits() || (want.is_nan() && f64::from_bits(got).is_nan())
    } else {
        let (y, x) = atan2_points_f32()[i];
        let (y, x) = (y as u32, x as u32);
        let want = gen32::atan2(f32::from_bits(y), f32::from_bits(x));
        u32::try_from(got)
            .is_ok_and(|g| g == want.to_bits() || (want.is_nan() && f32::from_bits(g).is_nan()))
    }
}

/// The C program and, by label, the calls it makes.
fn program(states: &[State]) -> (String, BTreeMap<String, Call>) {
    let mut c = String::from(
        "#include <inttypes.h>\n#include <stdio.h>\n#include <string.h>\n\
         #include \"agile_wrist.h\"\n\
         #include \"agile_wrist_f32.h\"\n\n\
         static void print_double(const double *x, size_t n)\n{\n    size_t i;\n    \
         for (i = 0; i < n; i++) {\n        printf(\" %.17g\", x[i]);\n    }\n}\n\n\
         static void print_float(const float *x, size_t n)\n{\n    size_t i;\n    \
         for (i = 0; i < n; i++) {\n        printf(\" %.9g\", (double)x[i]);\n    }\n}\n\n\
         int main(void)\n{\n",
    );
    let mut calls = BTreeMap::new();
    for (i, s) in states.iter().enumerate() {
        let s32 = (
            s.r.map(|x| x as f32),
            s.w.map(|x| x as f32),
            s.e.map(|x| x as f32),
            s.phi10.map(|x| x as f32),
            s.r_guess.map(|x| x as f32),
        );
        let arrays64: [(&str, Vec<String>); 5] = [
            ("r", s.r.iter().map(|x| format!("{x:?}")).collect()),
            ("w", s.w.iter().map(|x| format!("{x:?}")).collect()),
            ("e", s.e.iter().map(|x| format!("{x:?}")).collect()),
            ("phi10", s.phi10.iter().map(|x| format!("{x:?}")).collect()),
            (
                "r_guess",
                s.r_guess.iter().map(|x| format!("{x:?}")).collect(),
            ),
        ];
        let arrays32: [(&str, Vec<String>); 5] = [
            ("r", s32.0.iter().map(|x| format!("{x:?}")).collect()),
            ("w", s32.1.iter().map(|x| format!("{x:?}")).collect()),
            ("e", s32.2.iter().map(|x| format!("{x:?}")).collect()),
            ("phi10", s32.3.iter().map(|x| format!("{x:?}")).collect()),
            ("r_guess", s32.4.iter().map(|x| format!("{x:?}")).collect()),
        ];
        let both = [
            (
                &F64,
                arrays64,
                calls!(gen, (&s.r, &s.w, &s.e, &s.phi10, &s.r_guess)),
            ),
            (
                &F32,
                arrays32,
                calls!(gen32, (&s32.0, &s32.1, &s32.2, &s32.3, &s32.4)),
            ),
        ];
        for (p, arrays, list) in both {
            c.push_str("    {\n");
            for (name, values) in &arrays {
                c.push_str(&c_array(p, name, i, values));
            }
            for call in list {
                c.push_str(&c_call(p, &call, i));
                calls.insert(format!("{} {} {i}", p.label, call.name), call);
            }
            c.push_str("    }\n");
        }
    }
    c.push_str(&c_atan2("f64", "double", "aw_", 64, &atan2_points_f64()));
    c.push_str(&c_atan2("f32", "float", "aw_f32_", 32, &atan2_points_f32()));
    c.push_str("    return 0;\n}\n");
    (c, calls)
}

/// Units in the last place between two `f64` (`u64::MAX` for different signs or non-finite).
fn ulp_distance_f64(a: f64, b: f64) -> u64 {
    if a.to_bits() == b.to_bits() {
        0
    } else if a.is_finite() && b.is_finite() && a.is_sign_negative() == b.is_sign_negative() {
        a.to_bits().abs_diff(b.to_bits())
    } else {
        u64::MAX
    }
}

/// Units in the last place between two `f32` (`u64::MAX` for different signs or non-finite).
fn ulp_distance_f32(a: f32, b: f32) -> u64 {
    if a.to_bits() == b.to_bits() {
        0
    } else if a.is_finite() && b.is_finite() && a.is_sign_negative() == b.is_sign_negative() {
        u64::from(a.to_bits().abs_diff(b.to_bits()))
    } else {
        u64::MAX
    }
}

/// The field of an output that number `k` of its flat list belongs to, with the index in it.
fn field_of(call: &Call, k: usize) -> String {
    let mut start = 0;
    for (field, len) in call.fields.iter().zip(&call.lengths) {
        if k < start + len {
            return format!("{field}[{}]", k - start);
        }
        start += len;
    }
    format!("number {k}")
}

/// The differences of one `value` line from the Rust results (empty when it agrees).
fn compare(label: &str, status: &str, numbers: &[&str], call: &Call) -> String {
    let mut report = String::new();
    if status != "0" {
        let _ = writeln!(report, "{label}: status {status}, expected 0");
    }
    if numbers.len() != call.expected.len() {
        let _ = writeln!(
            report,
            "{label}: {} numbers, expected {} ({:?})",
            numbers.len(),
            call.expected.len(),
            call.fields
        );
        return report;
    }
    let f32 = label.starts_with("f32");
    for (k, (text, &want)) in numbers.iter().zip(&call.expected).enumerate() {
        // Distance in units in the last place of the precision (same-signed, finite numbers;
        // anything else is "far").
        let (got, ulps) = if f32 {
            let got: f32 = text.parse().expect("number");
            (f64::from(got), ulp_distance_f32(got, want as f32))
        } else {
            let got: f64 = text.parse().expect("number");
            (got, ulp_distance_f64(got, want))
        };
        if ulps != 0 {
            let _ = writeln!(
                report,
                "{label}: {} (number {k}): C {got:e}, Rust {want:e} ({ulps} ulp)",
                field_of(call, k)
            );
        }
    }
    report
}

#[test]
fn a_c_program_calls_every_function_of_the_no_std_staticlib_in_both_precisions() {
    let Some(cc) = compiler() else { return };
    let lib = build_staticlib();
    let dir = tempfile::tempdir().expect("temporary folder");
    let states = states();
    let (source, calls) = program(&states);
    std::fs::write(dir.path().join("main.c"), source).expect("write program");
    let include = workspace_root().join("capi").join("include");
    let exe = dir.path().join("main");
    let out = Command::new(&cc)
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O2",
            "-I",
        ])
        .arg(&include)
        .arg(dir.path().join("main.c"))
        .arg(&lib)
        // The host's precompiled `core` is built for unwinding and refers to
        // `rust_eh_personality` from unwind tables that nothing calls; dropping unused sections
        // drops the reference (bare-metal targets ship `core` built with `panic = "abort"`).
        .arg("-Wl,--gc-sections")
        .arg("-o")
        .arg(&exe)
        .output()
        .expect("run the C compiler");
    assert!(
        out.status.success(),
        "compiling or linking against {} failed:\n{}",
        lib.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe).output().expect("run the program");
    assert!(run.status.success(), "the C program failed");
    let text = String::from_utf8(run.stdout).expect("utf-8");

    let mut report = String::new();
    let mut seen = Vec::new();
    let mut null_checks = 0;
    let mut atan2_checks = 0;
    for line in text.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        match words.as_slice() {
            ["null", precision, name, state, argument, status, changed] => {
                null_checks += 1;
                if (*status, *changed) != ("1", "0") {
                    let _ = writeln!(
                        report,
                        "{precision} {name} {state}: argument {argument} null gave status \
                         {status}, output changed: {changed}"
                    );
                }
            }
            ["value", precision, name, state, status, numbers @ ..] => {
                let label = format!("{precision} {name} {state}");
                let call = calls.get(&label).expect("a call of the program");
                report.push_str(&compare(&label, status, numbers, call));
                seen.push(label);
            }
            ["atan2", precision, index, bits] => {
                let i: usize = index.parse().expect("index");
                let got = u64::from_str_radix(bits, 16).expect("bits");
                atan2_checks += 1;
                if !atan2_agrees(precision, i, got) {
                    let _ = writeln!(report, "{precision} atan2 at point {i}: C bits {got:x}");
                }
            }
            _ => panic!("unexpected line {line:?}"),
        }
    }
    seen.sort();
    let expected: Vec<&String> = calls.keys().collect();
    assert_eq!(seen.iter().collect::<Vec<_>>(), expected, "calls made");
    assert_eq!(seen.len(), 2 * 8 * states.len());
    let pointers: usize = calls.values().map(|c| c.args.len() + 1).sum();
    assert_eq!(null_checks, pointers, "null-pointer checks made");
    assert_eq!(
        atan2_checks,
        atan2_points_f64().len() + atan2_points_f32().len(),
        "atan2 calls made"
    );
    assert!(report.is_empty(), "C results differ from Rust:\n{report}");
}
