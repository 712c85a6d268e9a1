//! Driven by the generated manifest (`for_each_entry_point!`) and the generator's output
//! schema, so a new entry point is called and compared without editing this test.
//!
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

use agile_wrist_codegen::ir::Shape;
use agile_wrist_codegen::{entry_points, RobotParams};
use agile_wrist_generated as gen;
use agile_wrist_generated::f32 as gen32;

mod common;
use common::{build_staticlib, compiler, workspace_root};

/// The inputs of every entry point at one state, one field per argument name of the generated
/// manifest (`for_each_entry_point!`): R (row-major), w \[rad/s\], e \[rad/s^2\], and the
/// tracker's inputs (the actuated angles at R and a guess near R). An entry point with a new
/// argument name fails to compile here until the field is added.
struct Inputs<T> {
    r: [T; 9],
    w: [T; 3],
    e: [T; 3],
    phi10: [T; 3],
    r_guess: [T; 9],
}

impl Inputs<f64> {
    /// Every input rounded to `f32`.
    fn single(&self) -> Inputs<f32> {
        let f = |x: &[f64]| x.iter().map(|&v| v as f32).collect::<Vec<f32>>();
        Inputs {
            r: f(&self.r).try_into().expect("9"),
            w: f(&self.w).try_into().expect("3"),
            e: f(&self.e).try_into().expect("3"),
            phi10: f(&self.phi10).try_into().expect("3"),
            r_guess: f(&self.r_guess).try_into().expect("9"),
        }
    }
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

fn states() -> Vec<Inputs<f64>> {
    [
        ([0.2, 0.5, 1.0], 0.35, [0.3, -0.2, 0.5], [2.0, 1.0, -3.0]),
        ([1.0, 0.0, 0.0], 0.0, [0.0, 0.0, 1.5], [0.0, 0.0, 0.0]),
        ([1.0, 2.0, -1.0], 0.6, [-0.4, 0.1, 0.2], [0.5, -1.5, 1.0]),
    ]
    .into_iter()
    .map(|(axis, angle, w, e)| {
        let r = rotation(axis, angle);
        Inputs {
            r,
            w,
            e,
            phi10: gen::inverse_kinematics(&r).phi10,
            r_guess: rotation(axis, angle - 0.02),
        }
    })
    .collect()
}

/// The numbers of an output in the order of its fields (its `repr(C)` layout, that of the C
/// struct), widened to `f64` (exact for `f32`): read back from `Debug`, which prints every
/// field in order and every number so that it parses back to the same value (the shortest
/// round-trip decimal, `NaN`, `inf`); field and type names do not parse as numbers.
fn numbers<T: std::str::FromStr + Into<f64>>(output: &impl std::fmt::Debug) -> Vec<f64> {
    format!("{output:?}")
        .split(|c: char| "{}[]:,".contains(c) || c.is_whitespace())
        .filter_map(|word| word.parse::<T>().ok().map(Into::into))
        .collect()
}

/// The C field paths of output struct `ty` of the generator's schema (nested structs as
/// `validity.reach`), each with its number of values, in layout order.
fn fields(ty: &str) -> Vec<(String, usize)> {
    // The example robot's schema, with its lengths per base parameter resolved.
    static SCHEMA: std::sync::OnceLock<agile_wrist_codegen::ir::Schema> =
        std::sync::OnceLock::new();
    let schema = SCHEMA.get_or_init(|| {
        agile_wrist_codegen::model_for(&agile_wrist_codegen::RobotParams::agile_wrist())
            .expect("the example robot is valid")
            .schema
    });
    let schema = schema
        .get(ty)
        .unwrap_or_else(|| panic!("{ty} is not an output struct of the generator"));
    let mut out = Vec::new();
    for field in schema.fields.iter() {
        match field.shape {
            Shape::Scalar => out.push((field.name.to_owned(), 1)),
            Shape::Array(n) => out.push((field.name.to_owned(), n)),
            Shape::PerBaseParameter(_) => unreachable!("resolved by the model"),
            Shape::Struct(inner) => out.extend(
                fields(inner)
                    .into_iter()
                    .map(|(path, n)| (format!("{}.{path}", field.name), n)),
            ),
        }
    }
    out
}

/// One call of the C program: the entry point, its input arrays (name and numbers as C
/// literals), its output type, and what the Rust code gives (field paths, their lengths, the
/// values).
struct Call {
    name: &'static str,
    args: Vec<(&'static str, Vec<String>)>,
    ty: &'static str,
    fields: Vec<String>,
    lengths: Vec<usize>,
    expected: Vec<f64>,
}

impl Call {
    fn new(
        name: &'static str,
        args: Vec<(&'static str, Vec<String>)>,
        ty: &'static str,
        expected: Vec<f64>,
    ) -> Self {
        let (fields, lengths) = fields(ty).into_iter().unzip();
        Self {
            name,
            args,
            ty,
            fields,
            lengths,
            expected,
        }
    }
}

/// The callback of the generated manifest: a [`Call`] of every entry point of module `$g` at
/// the inputs `$s` (of its precision).
macro_rules! calls {
    (
        { $g:path, $s:expr } $real:ident; [$($type:ident),+];
        $(($name:ident, $batch:ident, $out:ident, [$($arg:ident: $len:literal),+]))+
    ) => {{
        use $g as g;
        let s = $s;
        vec![$(
            Call::new(
                stringify!($name),
                vec![$((stringify!($arg), s.$arg.iter().map(|x| format!("{x:?}")).collect())),+],
                stringify!($out),
                numbers::<$real>(&g::$name($(&s.$arg),+)),
            )
        ),+]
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

/// `const <real> <name>[n] = {...};` with every number exactly (shortest round-trip decimal,
/// with `f` for `float` so that the compiler rounds once).
fn c_array(p: &Precision, name: &str, values: &[String]) -> String {
    let items: Vec<String> = values
        .iter()
        .map(|x| format!("{x}{}", p.literal_suffix))
        .collect();
    format!(
        "        const {} {name}[{}] = {{{}}};\n",
        p.real,
        values.len(),
        items.join(", ")
    )
}

/// The C block of one call at one state: its input arrays, every argument null in turn, each
/// time into an output filled with a byte pattern (status, and whether the output changed),
/// then the call itself and every field of its output, one line each:
/// `null <label> <argument> <status> <changed>` and `value <label> <status> <numbers>`.
fn c_call(p: &Precision, call: &Call, state: usize) -> String {
    let label = format!("{} {} {state}", p.label, call.name);
    let mut args: Vec<String> = call.args.iter().map(|(a, _)| format!("&{a}")).collect();
    args.push("&out".into());
    let mut c = String::from("    {\n");
    for (name, values) in &call.args {
        c.push_str(&c_array(p, name, values));
    }
    let _ = write!(
        c,
        "        {prefix}{ty} out, before;\n        int s;\n        \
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
fn program(states: &[Inputs<f64>]) -> (String, BTreeMap<String, Call>) {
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
        let both = [
            (
                &F64,
                gen::for_each_entry_point!(calls {
                    agile_wrist_generated,
                    s
                }),
            ),
            (
                &F32,
                gen32::for_each_entry_point!(calls { agile_wrist_generated::f32, &s.single() }),
            ),
        ];
        for (p, list) in both {
            for call in list {
                c.push_str(&c_call(p, &call, i));
                calls.insert(format!("{} {} {i}", p.label, call.name), call);
            }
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
    // Every entry point of the generator's list, in both precisions, at every state.
    let entries = entry_points(&RobotParams::agile_wrist()).expect("valid robot");
    assert_eq!(seen.len(), 2 * entries.len() * states.len());
    for e in &entries {
        assert!(
            calls.contains_key(&format!("f32 {} 0", e.name)),
            "{}",
            e.name
        );
    }
    let pointers: usize = calls.values().map(|c| c.args.len() + 1).sum();
    assert_eq!(null_checks, pointers, "null-pointer checks made");
    assert_eq!(
        atan2_checks,
        atan2_points_f64().len() + atan2_points_f32().len(),
        "atan2 calls made"
    );
    assert!(report.is_empty(), "C results differ from Rust:\n{report}");
}
