//! The C99 backend: robot parameters in, a header and a source file out (pure, no IO).
//!
//! The functions are emitted from the same graph as the Rust code ([`crate::model_for`]), with the
//! same operations in the same order ([`crate::emit::c`]); the output structs are those of the
//! one schema the Rust printer renders too ([`crate::OUTPUT_SCHEMA`]), so they have the same
//! fields in the same order and the same layout as the `#[repr(C)]` Rust structs of that
//! precision. Every
//! public name starts with the prefix (`awm_` by default, [`CPrefix::DEFAULT`]): functions
//! `awm_kinematics`, types `awm_real`, `awm_Kinematics`, `awm_Validity` (the Rust type names,
//! so that `awm_Kinematics` does not collide with the function `awm_kinematics`), the validity
//! decision `awm_validity_status` with its status macros, and the include guard `AWM_MODEL_H` (the prefix
//! in capitals).

use std::fmt::Write as _;

use crate::emit::atan2::{c_function, max_ulp};
use crate::emit::c::{c_type, emit_c_function};
use crate::generate::model_for;
use crate::ir::{Atan2, Auxiliaries, OpCounts, Precision, Schedule, Shape};
use crate::outputs::OUTPUT_SCHEMA;
use crate::{ParamsError, RobotParams};

/// How to generate C: public fields with a [`Default`], in the style of [`crate::Options`];
/// the prefix is a [`CPrefix`], validated when made.
///
/// ```
/// use agile_wrist_codegen::{Atan2, COptions, CPrefix, Precision};
/// let options = COptions {
///     precision: Precision::F32,
///     atan2: Atan2::Platform,
///     prefix: CPrefix::new("rb_").expect("a C identifier"),
/// };
/// assert_eq!(options.header_name(), "rb_model.h");
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct COptions {
    /// The precision of every number (`double` by default).
    pub precision: Precision,
    /// Which `atan2` the angles use: the branch-free `<prefix>atan2` by default.
    pub atan2: Atan2,
    /// The prefix of every public name (`awm_` by default, [`CPrefix::DEFAULT`]).
    pub prefix: CPrefix,
}

/// The start of every public C name: `[A-Za-z_][A-Za-z0-9_]*`, not reserved by C.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CPrefix(String);

/// Why a prefix cannot start C names.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum PrefixError {
    /// Empty, or not `[A-Za-z_][A-Za-z0-9_]*`.
    #[error(
        "prefix `{0}` is not the start of a C identifier: use letters, digits and `_`, not \
         starting with a digit, for example `aw_`"
    )]
    NotAnIdentifier(String),
    /// A public name of the output would be an identifier that C reserves for the
    /// implementation or its library (C99 and C11 section 7.1.3 and the future library
    /// directions, 7.26 and 7.31).
    #[error("prefix `{prefix}` makes the C name `{name}`, which C reserves: {why}")]
    Reserved {
        /// The prefix given.
        prefix: String,
        /// The first public name that is reserved.
        name: String,
        /// Which rule reserves it.
        why: &'static str,
    },
    /// The longest public name would exceed the 63 significant characters that C99
    /// guarantees for internal identifiers and macro names (5.2.4.1).
    #[error(
        "prefix of {len} bytes is too long: the C name `{longest}...` would have more than 63 \
         characters, the length C99 guarantees to be significant; use at most {max} bytes"
    )]
    TooLong {
        /// Length of the prefix \[bytes\].
        len: usize,
        /// The start of the longest public name.
        longest: String,
        /// The longest prefix allowed \[bytes\].
        max: usize,
    },
}

use crate::generate::ENTRY_POINT_NAMES as ENTRY_POINTS;

/// Significant initial characters of an internal identifier or a macro name that every C99
/// compiler honours (C99 5.2.4.1).
const MAX_NAME: usize = 63;

/// Every public name of the C output for `prefix`: the number type, the output structs, the
/// atan2, the entry points (each `prefix` + name) and the include guard (the prefix in
/// capitals + `MODEL_H`), with whether it is a macro name (`true`) or an identifier with
/// external linkage or file scope (`false`).
fn public_names(prefix: &str) -> Vec<(String, bool)> {
    let mut names = vec![
        (format!("{prefix}real"), false),
        (format!("{prefix}atan2"), false),
    ];
    names.extend(
        OUTPUT_SCHEMA
            .structs
            .iter()
            .map(|s| (format!("{prefix}{}", s.name), false)),
    );
    names.extend(ENTRY_POINTS.iter().map(|f| (format!("{prefix}{f}"), false)));
    names.extend(
        crate::decision::c_public_suffixes()
            .into_iter()
            .map(|(name, is_macro)| (format!("{prefix}{name}"), is_macro)),
    );
    names.push((format!("{}MODEL_H", prefix.to_ascii_uppercase()), true));
    names
}

/// A reserved start of a macro name, the test of the character after it, and the reason.
type MacroRule = (&'static str, fn(u8) -> bool, &'static str);

/// Why C reserves `name`, if it does: for any use (`__`, `_` and a capital), at file scope
/// (`_`: every public name of the output has file scope), as the name of a macro of a
/// standard header (errno, signal, locale, inttypes, fenv, stdatomic) or of a function of
/// the library and its future directions (ctype, string, stdlib, wchar, complex, stdatomic,
/// threads). The patterns are those of C11 7.1.3 and 7.31, which include C99's 7.26.
fn reserved(name: &str, is_macro: bool) -> Option<&'static str> {
    let b = name.as_bytes();
    let after = |start: &str, next: fn(u8) -> bool| {
        name.strip_prefix(start)
            .and_then(|rest| rest.bytes().next())
            .is_some_and(next)
    };
    let lower = |c: u8| c.is_ascii_lowercase();
    let upper = |c: u8| c.is_ascii_uppercase();
    if b.first() == Some(&b'_') {
        return Some(
            if b.get(1)
                .is_some_and(|&c| c == b'_' || c.is_ascii_uppercase())
            {
                "names starting with `__` or `_` and a capital letter are reserved for any use"
            } else {
                "names starting with `_` are reserved at file scope"
            },
        );
    }
    if is_macro {
        let rules: [MacroRule; 8] = [
            (
                "E",
                |c| c.is_ascii_digit() || c.is_ascii_uppercase(),
                "macros `E` and a digit or capital belong to <errno.h>",
            ),
            (
                "SIG_",
                upper,
                "macros `SIG_` and a capital belong to <signal.h>",
            ),
            (
                "SIG",
                upper,
                "macros `SIG` and a capital belong to <signal.h>",
            ),
            (
                "LC_",
                upper,
                "macros `LC_` and a capital belong to <locale.h>",
            ),
            (
                "PRI",
                |c| c == b'X' || c.is_ascii_lowercase(),
                "macros `PRI` and `X` or a lowercase letter belong to <inttypes.h>",
            ),
            (
                "SCN",
                |c| c == b'X' || c.is_ascii_lowercase(),
                "macros `SCN` and `X` or a lowercase letter belong to <inttypes.h>",
            ),
            (
                "FE_",
                upper,
                "macros `FE_` and a capital belong to <fenv.h>",
            ),
            (
                "ATOMIC_",
                upper,
                "macros `ATOMIC_` and a capital belong to <stdatomic.h>",
            ),
        ];
        return rules
            .iter()
            .find(|(start, next, _)| after(start, *next))
            .map(|(_, _, why)| *why);
    }
    let rules: [(&str, &'static str); 11] = [
        (
            "is",
            "names `is` and a lowercase letter belong to <ctype.h>",
        ),
        (
            "to",
            "names `to` and a lowercase letter belong to <ctype.h>",
        ),
        (
            "str",
            "names `str` and a lowercase letter belong to <string.h> and <stdlib.h>",
        ),
        (
            "mem",
            "names `mem` and a lowercase letter belong to <string.h>",
        ),
        (
            "wcs",
            "names `wcs` and a lowercase letter belong to <wchar.h>",
        ),
        (
            "atomic_",
            "names `atomic_` and a lowercase letter belong to <stdatomic.h>",
        ),
        (
            "memory_",
            "names `memory_` and a lowercase letter belong to <stdatomic.h>",
        ),
        (
            "cnd_",
            "names `cnd_` and a lowercase letter belong to <threads.h>",
        ),
        (
            "mtx_",
            "names `mtx_` and a lowercase letter belong to <threads.h>",
        ),
        (
            "thrd_",
            "names `thrd_` and a lowercase letter belong to <threads.h>",
        ),
        (
            "tss_",
            "names `tss_` and a lowercase letter belong to <threads.h>",
        ),
    ];
    if name == "creal" {
        // The one library function that a prefix and a suffix of the output can spell.
        return Some("`creal` is a function of <complex.h>");
    }
    rules
        .iter()
        .find(|(start, _)| after(start, lower))
        .map(|(_, why)| *why)
}

impl CPrefix {
    /// The default prefix: `awm_` ("agile-wrist model"), not the `aw_` of the C ABI of the
    /// Rust library (`agile-wrist-capi`), so that a program can include `awm_model.h` and
    /// `agile_wrist.h` and link both (`capi/tests/coexistence.rs`).
    pub const DEFAULT: &'static str = "awm_";

    /// `prefix`, validated: the start of a C identifier, such that no public name of the
    /// output is reserved by C ([`PrefixError::Reserved`]: a leading `_`, `is`/`to`/`str`/`mem`
    /// and a lowercase letter, a guard `E...` or `SIG...`, ...) and every public name fits in
    /// the 63 significant characters of C99 ([`PrefixError::TooLong`]), which also keeps the
    /// file names `<prefix>model.h` short.
    pub fn new(prefix: &str) -> Result<Self, PrefixError> {
        let mut chars = prefix.chars();
        let first_ok = chars
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
        if !first_ok
            || !prefix
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_')
        {
            return Err(PrefixError::NotAnIdentifier(prefix.to_owned()));
        }
        let names = public_names(prefix);
        let longest_suffix = names.iter().map(|(n, _)| n.len() - prefix.len()).max();
        let max = MAX_NAME.saturating_sub(longest_suffix.unwrap_or(0));
        if prefix.len() > max {
            return Err(PrefixError::TooLong {
                len: prefix.len(),
                longest: prefix.chars().take(16).collect(),
                max,
            });
        }
        if let Some((name, why)) = names
            .iter()
            .find_map(|(name, is_macro)| reserved(name, *is_macro).map(|why| (name, why)))
        {
            return Err(PrefixError::Reserved {
                prefix: prefix.to_owned(),
                name: name.clone(),
                why,
            });
        }
        Ok(Self(prefix.to_owned()))
    }

    /// The prefix.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl Default for CPrefix {
    /// `awm_` ([`CPrefix::DEFAULT`]).
    fn default() -> Self {
        Self(Self::DEFAULT.to_owned())
    }
}

impl COptions {
    /// File name of the header: `<prefix>model.h`.
    pub fn header_name(&self) -> String {
        format!("{}model.h", self.prefix.as_str())
    }

    /// File name of the source: `<prefix>model.c`.
    pub fn source_name(&self) -> String {
        format!("{}model.c", self.prefix.as_str())
    }
}

/// A schema doc as one C comment paragraph: its lines joined by spaces, made [`plain`].
fn doc_of(doc: &str) -> String {
    let lines: Vec<&str> = doc.lines().map(str::trim).collect();
    plain(&lines.join(" "))
}

/// Rustdoc escapes removed, and nothing that would end a C comment.
fn plain(text: &str) -> String {
    text.replace("\\[", "[")
        .replace("\\]", "]")
        .replace("*/", "* /")
}

/// The robot's name as text for a C comment: any string the loader accepts, made inert and
/// readable. Printable ASCII stays as it is, except what the C compiler acts on inside a
/// comment, which is written as a Rust-style escape `\u{hex}` (so the name reads as in the
/// Rust header's `escape_default`):
/// - every backslash: a backslash at the end of a line (the name is word-wrapped) splices the
///   next line (translation phase 2);
/// - a `/` after a `*` (`*/` ends the comment) and a `*` after a `/` (`/*` fails `-Wcomment`);
/// - a `?` after a `?`: trigraphs (`??/` is a backslash in C99, phase 1);
/// - every other character (controls such as a newline, everything outside ASCII, among them
///   the bidirectional controls that fail `-Wbidi-chars`).
///
/// The result is printable ASCII with no `\` before a space or the end, no `*/`, `/*` or `??`,
/// so it neither ends the comment nor changes the lines around it, wherever it is wrapped.
/// The text around it in the output never starts or ends with `*` or `/` next to it.
fn comment_safe(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    let mut previous = None;
    for c in name.chars() {
        let escape = match c {
            '\\' => true,
            '/' => previous == Some('*'),
            '*' => previous == Some('/'),
            '?' => previous == Some('?'),
            ' '..='~' => false,
            _ => true,
        };
        if escape {
            let _ = write!(out, "\\u{{{:x}}}", u32::from(c));
            previous = Some('}');
        } else {
            out.push(c);
            previous = Some(c);
        }
    }
    out
}

/// Wraps `text` into ` * ` comment lines of at most about 96 characters.
fn comment_lines(text: &str, indent: &str) -> String {
    let mut out = String::new();
    for paragraph in text.split("\n\n") {
        let mut line = String::new();
        for word in paragraph.split_whitespace() {
            if !line.is_empty() && line.len() + word.len() + 1 > 92 {
                let _ = writeln!(out, "{indent} * {line}");
                line.clear();
            }
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
        if !line.is_empty() {
            let _ = writeln!(out, "{indent} * {line}");
        }
        let _ = writeln!(out, "{indent} *");
    }
    // No trailing empty comment line.
    if out.ends_with(&format!("{indent} *\n")) {
        out.truncate(out.len() - indent.len() - 3);
    }
    out
}

/// The C header and source (`(<prefix>model.h, <prefix>model.c)`) of every entry point of the
/// model for `params`: pure, deterministic, no IO.
///
/// # Errors
/// The error of [`RobotParams::validate`] (naming the field) when `params` is not valid.
pub fn generate_c(
    params: &RobotParams,
    options: &COptions,
) -> Result<(String, String), ParamsError> {
    let m = model_for(params)?;
    let prefix = options.prefix.as_str();
    let real = format!("{prefix}real");
    let guard = format!("{}MODEL_H", prefix.to_ascii_uppercase());
    let c_real = c_type(options.precision);
    // The functions are built by this crate: an invalid one is a generator bug.
    let schedules = m
        .schedules(options.precision)
        .unwrap_or_else(|err| panic!("C backend: {err}"));
    let functions: Vec<_> = schedules
        .iter()
        .map(|s| {
            emit_c_function(s, options.atan2, prefix, &real)
                .unwrap_or_else(|err| panic!("C backend: {err}"))
        })
        .collect();
    let total: OpCounts = schedules.iter().map(Schedule::counts).sum();
    let auxiliaries = Auxiliaries::of(&total, options.atan2);

    let banner = format!(
        "/* @generated by agile-wrist-codegen {} from {} ({c_real}); do not edit.\n * Rebuilt by \
         `agile-wrist codegen --lang c --precision {} --prefix {prefix} --out DIR`\n * (or \
         `agile_wrist_codegen::generate_c`). */\n",
        env!("CARGO_PKG_VERSION"),
        comment_safe(&params.name),
        options.precision.rust_type(),
    );

    let mut h = banner.clone();
    let _ = write!(
        h,
        "\n#ifndef {guard}\n#define {guard}\n\n/*\n{}\n */\n\n",
        comment_lines(
            &format!(
                "Kinematics and inverse dynamics of the robot \"{name}\", a 3-RRR spherical parallel \
                 wrist (docs/model.md sections 4-6): straight-line C99 functions of fixed cost, no allocation, no \
                 static state, no branch, no loop; numbers are `{real}` ({c_real}).\n\n\
                 Inputs: `r` is the platform orientation R = a_P0 as 9 numbers in row-major \
                 order, r[3 i + j] = R[i][j] (row n of R is axis n of the platform frame in T0 \
                 components); `w` [rad/s] and `e` [rad/s^2] are the angular velocity and \
                 acceleration of the platform in T0 components. SI units throughout: angles in \
                 rad within (-pi, pi], rates in rad/s, accelerations in rad/s^2, torques in N m, \
                 powers in W. Per-leg arrays are in the order A, B, C.\n\n\
                 The functions never fail: every result comes with the validity figures \
                 (`{prefix}Validity`, or reach and rho_sq for inverse kinematics), from which \
                 `{prefix}validity_status` decides whether it means anything, as the Rust \
                 runtime does (docs/model.md section 12; the tolerances are those of \
                 agile_wrist_params::validity). Inputs must be finite and R a rotation \
                 (orthonormal within {rotation:e}, det +1); outside these the numbers are \
                 meaningless (possibly NaN or infinite), never undefined behaviour.\n\n\
                 Names: the default prefix `{default}` differs from the `aw_` of the C ABI of \
                 the Rust library (agile-wrist-capi, agile_wrist.h), so that one program can \
                 include and link both.\n\n\
                 Contract: every pointer must be valid and non-null, the arrays of the stated \
                 lengths; `out` may not overlap the inputs. Compile without floating-point \
                 contraction or reassociation (the default of -std=c99 in gcc and clang; no \
                 -ffast-math) to get exactly the operations of the Rust code.",
                name = comment_safe(&params.name),
                rotation = agile_wrist_params::validity::ROTATION_TOLERANCE,
                default = CPrefix::DEFAULT,
            ),
            ""
        )
        .trim_end_matches('\n')
    );
    let _ = write!(
        h,
        "#ifdef __cplusplus\nextern \"C\" {{\n#endif\n\n/** The number type: {c_real}. */\ntypedef {c_real} {real};\n"
    );
    for s in m.schema.structs.iter() {
        let _ = write!(
            h,
            "\n/**\n{} */\ntypedef struct {prefix}{name} {{\n",
            comment_lines(&doc_of(s.doc), ""),
            name = s.name
        );
        for field in s.fields.iter() {
            let (ty, len) = match field.shape {
                Shape::Scalar => (real.clone(), String::new()),
                Shape::Array(n) => (real.clone(), format!("[{n}]")),
                Shape::Struct(t) => (format!("{prefix}{t}"), String::new()),
                Shape::PerBaseParameter(_) => crate::emit::rust::unresolved(s.name),
            };
            let _ = writeln!(
                h,
                "    /** {} */\n    {ty} {}{len};",
                doc_of(field.doc),
                field.name
            );
        }
        let _ = writeln!(h, "}} {prefix}{name};", name = s.name);
    }
    h.push_str(&crate::decision::c_declarations(prefix));
    if auxiliaries.atan2 == Some(Atan2::BranchFree) {
        let max_ulp = max_ulp(options.precision);
        let doc = format!(
            "Four-quadrant arc tangent of y / x in [-pi, pi], branch-free: the same instructions \
             for every input (docs/model.md section 13), which the angles of every function \
             use. At most {max_ulp} ulp from the platform's atan2 over the plane; zeros, axes, \
             infinities and the -pi/pi seam as in C99 Annex F; NaN in, NaN out (a NaN of \
             unspecified sign and payload)."
        );
        let _ = write!(
            h,
            "\n/**\n{} */\n{real} {prefix}atan2({real} y, {real} x);\n",
            comment_lines(&doc, "")
        );
    }
    for (f, c) in m.functions.iter().zip(&functions) {
        let mut doc = plain(&f.doc);
        doc.push_str("\n\n");
        for a in &f.args {
            let _ = write!(doc, "`{}`: {}. ", a.name, plain(&a.doc).replace('`', ""));
        }
        let _ = write!(
            doc,
            "`out`: the result.\n\nOperation count: {} ({} arithmetic).",
            c.ops,
            c.ops.arithmetic()
        );
        let _ = write!(
            h,
            "\n/**\n{} */\n{};\n",
            comment_lines(&doc, ""),
            c.prototype
        );
    }
    let _ = write!(
        h,
        "\n#ifdef __cplusplus\n}}\n#endif\n\n#endif /* {guard} */\n"
    );

    let mut c = banner;
    let _ = writeln!(
        c,
        "\n#include <math.h>\n#include <stdint.h>\n\n#include \"{}\"",
        options.header_name()
    );
    if auxiliaries.atan2 == Some(Atan2::BranchFree) {
        c.push('\n');
        c.push_str(&c_function(options.precision, prefix, &real));
    }
    for f in &functions {
        c.push('\n');
        c.push_str(&f.definition);
    }
    c.push('\n');
    c.push_str(&crate::decision::c_definition(prefix));
    Ok((h, c))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefixes_must_start_c_identifiers() {
        for good in ["aw_", "x", "robot2_", "A_", "e_", "i", "sg", "c_"] {
            assert!(CPrefix::new(good).is_ok(), "{good}");
        }
        for bad in ["", "2x", "a-b", "a b", "é_", "aw;"] {
            assert!(
                matches!(CPrefix::new(bad), Err(PrefixError::NotAnIdentifier(_))),
                "{bad}"
            );
        }
        for (reserved, name) in [
            ("__x", "__xreal"),
            ("_X", "_Xreal"),
            ("_", "_real"),
            ("_a", "_areal"),
            ("e", "EMODEL_H"),
            ("Error", "ERRORMODEL_H"),
            ("sig", "SIGMODEL_H"),
            ("lc_", "LC_MODEL_H"),
            ("is", "isreal"),
            ("to", "toreal"),
            ("str", "strreal"),
            ("st", "streal"),
            ("mem", "memreal"),
            ("sig_", "SIG_MODEL_H"),
            ("c", "creal"),
            ("atomic_", "atomic_real"),
        ] {
            match CPrefix::new(reserved) {
                Err(PrefixError::Reserved { name: got, .. }) => assert_eq!(got, name, "{reserved}"),
                other => panic!("{reserved}: {other:?}"),
            }
        }
        // The longest public name is the entry point `inverse_dynamics_simplified_derivatives`
        // (39 characters), so 63 - 39 = 24 characters are left for the prefix.
        let longest = "p".repeat(24);
        assert!(CPrefix::new(&longest).is_ok());
        for len in [25, 241] {
            let err = CPrefix::new(&"p".repeat(len)).expect_err("too long");
            assert!(matches!(err, PrefixError::TooLong { max: 24, .. }), "{err}");
        }
    }

    #[test]
    fn every_public_name_starts_with_the_prefix() {
        let options = COptions {
            precision: Precision::F32,
            prefix: CPrefix::new("rb_").unwrap(),
            ..COptions::default()
        };
        let (h, c) = generate_c(&RobotParams::agile_wrist(), &options).unwrap();
        assert!(h.contains("typedef float rb_real;"), "{h}");
        assert!(h.contains("#ifndef RB_MODEL_H"));
        assert!(c.contains("#include \"rb_model.h\""));
        for name in [
            "void rb_inverse_kinematics(const rb_real r[9], rb_InverseKinematics *out);",
            "void rb_kinematics(const rb_real r[9], const rb_real w[3], const rb_real e[3], rb_Kinematics *out);",
            "void rb_inverse_dynamics_complete(const rb_real r[9], const rb_real w[3], const rb_real e[3], rb_Dynamics *out);",
            "void rb_inverse_dynamics_simplified(",
            "} rb_Validity;",
            "    rb_Validity validity;",
        ] {
            assert!(h.contains(name), "{name} missing from\n{h}");
        }
        // Typedef, struct, function and macro names: each starts with the prefix.
        for line in h.lines() {
            for start in ["typedef ", "} ", "void ", "#define "] {
                if let Some(rest) = line.strip_prefix(start) {
                    let rest = rest.trim_start_matches("struct ");
                    let rest = rest.split_whitespace().last().unwrap_or("");
                    let name = if start == "void " || start == "#define " {
                        line[start.len()..].split(['(', ' ']).next().unwrap_or("")
                    } else {
                        rest.trim_end_matches([';', '{'])
                    };
                    if !name.is_empty() {
                        assert!(
                            name.starts_with("rb_") || name.starts_with("RB_"),
                            "`{name}` in `{line}`"
                        );
                    }
                }
            }
        }
        // Only the validity decision widens to double, to decide exactly as the Rust runtime.
        let model_code = &c[..c.find("int rb_validity_status(").expect("decision")];
        assert!(!model_code.contains("double") && !h.contains("double "));
        assert!(h.contains("rb_real rb_atan2(rb_real y, rb_real x);"), "{h}");
    }

    #[test]
    fn the_atan2_is_branch_free_or_the_platforms() {
        let params = RobotParams::agile_wrist();
        for precision in [Precision::F64, Precision::F32] {
            let branch_free = COptions {
                precision,
                ..COptions::default()
            };
            let (h, c) = generate_c(&params, &branch_free).unwrap();
            let start = c.find("awm_real awm_atan2(").expect("awm_atan2 defined");
            let body = &c[start..start + c[start..].find("\n}\n").expect("end")];
            for branch in ["if", "?", "for", "while", "switch", "&&", "||", "goto"] {
                let found = body
                    .split(|ch: char| !(ch.is_alphanumeric() || "?&|".contains(ch)))
                    .any(|token| token == branch);
                assert!(!found, "`{branch}` in\n{body}");
            }
            assert!(c.contains("awm_atan2(t") && !c.contains(" atan2(") && !c.contains("atan2f("));
            assert!(h.contains("awm_atan2("));
            let platform = COptions {
                precision,
                atan2: Atan2::Platform,
                ..COptions::default()
            };
            let (h, c) = generate_c(&params, &platform).unwrap();
            let call = match precision {
                Precision::F64 => "atan2(t",
                Precision::F32 => "atan2f(t",
            };
            assert!(c.contains(call) && !c.contains("awm_atan2") && !h.contains("awm_atan2"));
        }
    }

    #[test]
    fn the_prefix_check_knows_every_public_name_of_the_header() {
        // Every name the header declares (typedefs, structs, functions, macros), read from
        // the output, is one of `public_names`, and the entry points are the model's.
        let options = COptions {
            prefix: CPrefix::new("rb_").unwrap(),
            ..COptions::default()
        };
        let (h, _) = generate_c(&RobotParams::agile_wrist(), &options).unwrap();
        let known: Vec<String> = public_names("rb_").into_iter().map(|(n, _)| n).collect();
        let mut declared = Vec::new();
        for line in h.lines() {
            let name = if let Some(rest) = line.strip_prefix("#define ") {
                rest.split(' ').next()
            } else if let Some(rest) = line.strip_prefix("typedef ") {
                rest.trim_end_matches(';')
                    .split([' ', '{'])
                    .filter(|w| !w.is_empty())
                    .nth(1)
            } else if let Some(rest) = line.strip_prefix("} ") {
                Some(rest.trim_end_matches(';'))
            } else if line.starts_with("void ") || line.starts_with("rb_real rb_") {
                line.split(' ').nth(1).and_then(|w| w.split('(').next())
            } else {
                None
            };
            declared.extend(name.map(str::to_owned));
        }
        assert!(declared.len() > 20, "{declared:?}");
        for name in &declared {
            assert!(known.contains(name), "{name} is not in public_names");
        }
        let model: Vec<String> = crate::model_for(&RobotParams::agile_wrist())
            .unwrap()
            .functions
            .iter()
            .map(|f| f.name.clone())
            .collect();
        assert_eq!(model, ENTRY_POINTS);
    }

    #[test]
    fn robot_names_are_inert_in_comments() {
        for (name, safe) in [
            ("Agile Wrist", "Agile Wrist"),
            ("a*/b", "a*\\u{2f}b"),
            ("a/*b", "a/\\u{2a}b"),
            (
                "*\\\n/ int injected = 42; /*",
                "*\\u{5c}\\u{a}/ int injected = 42; /\\u{2a}",
            ),
            ("x??/", "x?\\u{3f}/"),
            ("???", "?\\u{3f}?"),
            ("a\u{202e}b\u{0}", "a\\u{202e}b\\u{0}"),
            ("M\u{fc}ller\t", "M\\u{fc}ller\\u{9}"),
        ] {
            assert_eq!(comment_safe(name), safe, "{name:?}");
        }
    }
}
