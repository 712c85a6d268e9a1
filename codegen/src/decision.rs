//! The validity decision as code (docs/model.md section 12): its thresholds and status codes,
//! read from `agile_wrist_params::validity` (the one definition the runtime's
//! `agile_wrist::validity::check` uses too), rendered as constants of the generated Rust (which
//! the C ABI `agile-wrist-capi` decides with) and as the decision function of the C backend.

use std::fmt::Write as _;

use agile_wrist_params::validity::{
    LEG_SINGULARITY_TOLERANCE, PARALLEL_SINGULARITY_TOLERANCE, STATUS_LEG_SINGULAR, STATUS_OK,
    STATUS_PARALLEL_SINGULAR, STATUS_UNREACHABLE,
};
use proc_macro2::{Span, TokenStream};
use quote::{format_ident, quote};

/// The legs in the order of every array.
const LEGS: [char; 3] = ['A', 'B', 'C'];

/// A `f64` as the shortest text that reads back as the same number, in exponent form
/// (`1e-7`): Rust, C and cbindgen all parse it to the same bits.
fn float_text(x: f64) -> String {
    format!("{x:e}")
}

/// The status codes after the prefix, with their values and docs, in the order of the header:
/// `STATUS_OK`, `STATUS_UNREACHABLE_A`, ..., `STATUS_LEG_SINGULAR_C`,
/// `STATUS_PARALLEL_SINGULAR`.
fn status_codes() -> Vec<(String, i32, String)> {
    let mut codes = vec![(
        "STATUS_OK".to_owned(),
        STATUS_OK,
        "the validity figures are valid.".to_owned(),
    )];
    for (i, leg) in LEGS.iter().enumerate() {
        codes.push((
            format!("STATUS_UNREACHABLE_{leg}"),
            STATUS_UNREACHABLE[i],
            format!("leg {leg} cannot reach (rho^2 - D^2 < 0)."),
        ));
    }
    for (i, leg) in LEGS.iter().enumerate() {
        codes.push((
            format!("STATUS_LEG_SINGULAR_{leg}"),
            STATUS_LEG_SINGULAR[i],
            format!(
                "leg {leg} is singular (rho and |D|, or |det Z|, below the leg tolerance, or NaN)."
            ),
        ));
    }
    codes.push((
        "STATUS_PARALLEL_SINGULAR".to_owned(),
        STATUS_PARALLEL_SINGULAR,
        "parallel singularity (|det K det Z_A det Z_B det Z_C| below its tolerance, or NaN)."
            .to_owned(),
    ));
    codes
}

/// The public names the C decision adds after the prefix, with whether each is a macro: the
/// status codes, the two tolerances and the function `validity_status`.
pub(crate) fn c_public_suffixes() -> Vec<(String, bool)> {
    let mut names: Vec<(String, bool)> = status_codes()
        .into_iter()
        .map(|(name, _, _)| (name, true))
        .collect();
    names.push(("LEG_TOLERANCE".to_owned(), true));
    names.push(("PARALLEL_TOLERANCE".to_owned(), true));
    names.push(("validity_status".to_owned(), false));
    names
}

/// The constants of the generated Rust: the two tolerances (`f64` in every precision: the
/// decision is taken on the figures widened to `f64`) and the status codes but `STATUS_OK`
/// (the C ABI has its own, with the same value 0).
pub(crate) fn rust_constants() -> TokenStream {
    let leg = syn::LitFloat::new(
        &format!("{}f64", float_text(LEG_SINGULARITY_TOLERANCE)),
        Span::call_site(),
    );
    let parallel = syn::LitFloat::new(
        &format!("{}f64", float_text(PARALLEL_SINGULARITY_TOLERANCE)),
        Span::call_site(),
    );
    let codes = status_codes()
        .into_iter()
        .filter(|(_, value, _)| *value != STATUS_OK)
        .map(|(name, value, doc)| {
            let name = format_ident!("{name}");
            let value = proc_macro2::Literal::i32_unsuffixed(value);
            let doc = format!(" Validity status (docs/model.md section 12): {doc}");
            quote! {
                #[doc = #doc]
                pub const #name: i32 = #value;
            }
        });
    quote! {
        /// A leg is singular when `|det Z|`, or rho and |D|, are below this tolerance
        /// (docs/model.md section 12; `agile_wrist_params::validity::LEG_SINGULARITY_TOLERANCE`).
        pub const LEG_SINGULARITY_TOLERANCE: f64 = #leg;
        /// The mechanism is in a parallel singularity when
        /// `|det K det Z_A det Z_B det Z_C|` is below this tolerance (docs/model.md section 12;
        /// `agile_wrist_params::validity::PARALLEL_SINGULARITY_TOLERANCE`).
        pub const PARALLEL_SINGULARITY_TOLERANCE: f64 = #parallel;
        #(#codes)*
    }
}

/// The header part of the C decision: the status macros, the tolerance macros and the
/// prototype of `<prefix>validity_status`, with their docs.
pub(crate) fn c_declarations(prefix: &str) -> String {
    let mut h = String::new();
    for (name, value, doc) in status_codes() {
        let _ = write!(
            h,
            "\n/** Status of {prefix}validity_status: {doc} */\n#define {prefix}{name} {value}\n"
        );
    }
    let _ = write!(
        h,
        "\n/** A leg is singular when |det Z|, or rho and |D|, are below this tolerance \
         (agile_wrist_params::validity::LEG_SINGULARITY_TOLERANCE). */\n\
         #define {prefix}LEG_TOLERANCE {}\n\
         \n/** The mechanism is in a parallel singularity when |det K det Z_A det Z_B det Z_C| is \
         below this\n * tolerance (agile_wrist_params::validity::PARALLEL_SINGULARITY_TOLERANCE). \
         */\n#define {prefix}PARALLEL_TOLERANCE {}\n",
        float_text(LEG_SINGULARITY_TOLERANCE),
        float_text(PARALLEL_SINGULARITY_TOLERANCE),
    );
    let _ = write!(
        h,
        "\n/**\n * The validity decision of docs/model.md section 12, as `agile_wrist::validity::check` \
         takes it in\n * Rust: the figures (widened to double) checked leg by leg A, B, C, first \
         reach (leg-singular\n * when rho^2 and D^2 = rho^2 - reach are both below {prefix}LEG_TOLERANCE^2, \
         then unreachable\n * when reach < 0), then |det_z| < {prefix}LEG_TOLERANCE per leg, then \
         parallel-singular when\n * |det_k det_z[0] det_z[1] det_z[2]| < {prefix}PARALLEL_TOLERANCE; \
         a NaN figure counts as below.\n * Returns {prefix}STATUS_OK or the status of the first check \
         that fails (naming the leg).\n * Branch-free like the model functions. For the mass \
         matrix, which stays finite at a parallel\n * singularity, {prefix}STATUS_PARALLEL_SINGULAR \
         leaves M and h meaningful.\n */\nint {prefix}validity_status(const {prefix}Validity *v);\n"
    );
    h
}

/// The definition of `<prefix>validity_status`: every check computed as 0 or 1 without a
/// branch (`!(x >= t)` is `x < t` or NaN), then the first failing one selected by arithmetic,
/// from the last check to the first.
pub(crate) fn c_definition(prefix: &str) -> String {
    let tol = LEG_SINGULARITY_TOLERANCE;
    let tol_sq = float_text(tol * tol);
    let tol = float_text(tol);
    let parallel = float_text(PARALLEL_SINGULARITY_TOLERANCE);
    let mut c = format!(
        "int {prefix}validity_status(const {prefix}Validity *v)\n{{\n    \
         /* The tolerances of agile_wrist_params::validity; {tol_sq} is {tol}^2 rounded as in Rust. */\n    \
         const double tol = {tol};\n    const double tol_sq = {tol_sq};\n    \
         const double parallel = {parallel};\n"
    );
    let mut checks = Vec::new();
    for (i, leg) in LEGS.iter().enumerate() {
        let l = leg.to_ascii_lowercase();
        let _ = write!(
            c,
            "    const double reach_{l} = (double)v->reach[{i}];\n    \
             const double rho_sq_{l} = (double)v->rho_sq[{i}];\n    \
             const double det_z_{l} = (double)v->det_z[{i}];\n    \
             const int reach_singular_{l} = !(rho_sq_{l} >= tol_sq) & !(rho_sq_{l} - reach_{l} >= tol_sq);\n    \
             const int unreachable_{l} = reach_{l} < 0.0;\n"
        );
        checks.push((format!("reach_singular_{l}"), STATUS_LEG_SINGULAR[i]));
        checks.push((format!("unreachable_{l}"), STATUS_UNREACHABLE[i]));
    }
    for (i, leg) in LEGS.iter().enumerate() {
        let l = leg.to_ascii_lowercase();
        let _ = writeln!(
            c,
            "    const int det_z_singular_{l} = !(fabs(det_z_{l}) >= tol);"
        );
        checks.push((format!("det_z_singular_{l}"), STATUS_LEG_SINGULAR[i]));
    }
    let _ = writeln!(
        c,
        "    const int parallel_singular = \
         !(fabs((double)v->det_k * det_z_a * det_z_b * det_z_c) >= parallel);"
    );
    checks.push(("parallel_singular".to_owned(), STATUS_PARALLEL_SINGULAR));
    let _ = writeln!(
        c,
        "    /* The first failing check wins: select from the last to the first. */\n    \
         int status = {STATUS_OK};"
    );
    for (check, code) in checks.iter().rev() {
        let _ = writeln!(c, "    status += {check} * ({code} - status);");
    }
    c.push_str("    return status;\n}\n");
    c
}
