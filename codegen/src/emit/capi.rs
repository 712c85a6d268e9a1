//! The C ABI shell over the generated Rust code: one `extern "C"` function per entry point and
//! precision, printed from the model's list of [`Function`]s (names, docs, arguments, output
//! structs), so that a new entry point reaches C without a hand-written wrapper.
//!
//! Each function takes every argument as a nullable pointer to its array (`Option<&[f64; N]>`,
//! the layout of a C pointer) and the output as `Option<&mut Output>`, writes the generated
//! function's result and returns `STATUS_OK`, or writes nothing and returns
//! `STATUS_NULL_POINTER` when a pointer is null. The printed file is Rust source for a module
//! of the `agile-wrist-capi` crate; cbindgen reads it (it does not expand macros, hence source
//! rather than a macro over the manifest) to write the C header.

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use super::rust::{format_file, ident};
use crate::generate::model_for;
use crate::ir::{Function, Precision};
use crate::outputs::OUTPUT_SCHEMA;
use crate::{ParamsError, RobotParams};

/// The line every C function's doc ends with: the contract of its pointers.
const STATUS_DOC: &str =
    "Returns [`STATUS_OK`], or [`STATUS_NULL_POINTER`] (writing nothing) if an argument is null.";

/// The C name of entry point `name` in `precision`: `aw_name` for `f64`, `aw_f32_name` for
/// `f32`, so that both headers can be included together.
pub fn c_function_name(name: &str, precision: Precision) -> String {
    match precision {
        Precision::F64 => format!("aw_{name}"),
        Precision::F32 => format!("aw_f32_{name}"),
    }
}

/// The Rust path of the generated module the shell calls, in `precision`.
fn generated_module(precision: Precision) -> TokenStream {
    match precision {
        Precision::F64 => quote!(agile_wrist_generated),
        Precision::F32 => quote!(agile_wrist_generated::f32),
    }
}

/// The module doc of the shell in `precision` (its header, C type and naming).
fn module_doc(precision: Precision) -> &'static str {
    match precision {
        Precision::F64 => {
            "The `f64` functions (header `agile_wrist.h`, C type `double`): one per entry point of\n\
             `agile_wrist_generated`, named `aw_<entry point>`, output types `aw_Dynamics`, ... in C."
        }
        Precision::F32 => {
            "The `f32` functions (feature `f32`, header `agile_wrist_f32.h`, C type `float`): one per\n\
             entry point of `agile_wrist_generated::f32`, named `aw_f32_<entry point>`, output types\n\
             `aw_f32_Dynamics`, ... in C, so that both headers can be included together."
        }
    }
}

/// Width of the doc text: with `/// ` (Rust) or ` * ` (the C header) the lines stay within 96
/// columns, and cbindgen, which measures a declaration with its comment, keeps a signature
/// that fits on one line.
const DOC_WIDTH: usize = 92;

/// `text` as lines of at most [`DOC_WIDTH`] characters (a longer word on a line of its own),
/// continuation lines indented by `indent` spaces.
fn wrap(text: &str, indent: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.trim_start().is_empty() && line.len() + 1 + word.len() > DOC_WIDTH {
            lines.push(std::mem::replace(&mut line, " ".repeat(indent)));
        } else if !line.trim_start().is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    lines.push(line);
    lines
}

/// The doc lines of the C function of `f`: the entry point's doc, its arguments, the `f64`
/// name it is the `f32` form of, and the pointer contract, wrapped ([`wrap`]).
fn doc_lines(f: &Function, precision: Precision) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for paragraph in f.doc.split("\n\n") {
        if !lines.is_empty() {
            lines.push(String::new());
        }
        lines.extend(wrap(paragraph, 0));
    }
    lines.push(String::new());
    lines.push("# Arguments".to_owned());
    lines.push(String::new());
    for a in &f.args {
        let item = format!("- `{}`: {} numbers, {}", a.name, a.len, a.doc.trim());
        lines.extend(wrap(&item, 2));
    }
    lines.push("- `out`: the result".to_owned());
    lines.push(String::new());
    let mut contract = String::new();
    if precision == Precision::F32 {
        contract = format!(
            "The `f32` form of `{}`. ",
            c_function_name(&f.name, Precision::F64)
        );
    }
    contract.push_str(STATUS_DOC);
    lines.extend(wrap(&contract, 0));
    lines
        .into_iter()
        .map(|l| if l.is_empty() { l } else { format!(" {l}") })
        .collect()
}

/// The `extern "C"` function of entry point `f` in `precision`.
fn c_function(f: &Function, precision: Precision) -> TokenStream {
    let real = ident(precision.rust_type());
    let c_name = format_ident!("{}", c_function_name(&f.name, precision));
    let name = ident(&f.name);
    let out_type = ident(&f.return_type);
    let args: Vec<_> = f.args.iter().map(|a| ident(&a.name)).collect();
    let lens = f.args.iter().map(|a| Literal::usize_unsuffixed(a.len));
    let docs = doc_lines(f, precision)
        .into_iter()
        .map(|line| quote!(#[doc = #line]));
    quote! {
        #(#docs)*
        #[no_mangle]
        pub extern "C" fn #c_name(#(#args: Option<&[#real; #lens]>,)* out: Option<&mut #out_type>) -> i32 {
            match (#(#args,)* out) {
                (#(Some(#args),)* Some(out)) => {
                    *out = gen::#name(#(#args),*);
                    STATUS_OK
                }
                _ => STATUS_NULL_POINTER,
            }
        }
    }
}

/// The Rust source of the C ABI module of `functions` in `precision` (`capi/src/f64.rs` or
/// `capi/src/f32.rs`), formatted, after a `// @generated` line naming `robot`.
///
/// # Panics
/// If the tokens do not parse, or a function does not return a struct of [`OUTPUT_SCHEMA`]:
/// both are bugs of the generator (the functions are built by this crate).
pub fn capi_module(functions: &[Function], precision: Precision, robot: &str) -> String {
    let module = generated_module(precision);
    let mut types: Vec<&str> = OUTPUT_SCHEMA.structs.iter().map(|s| s.name).collect();
    types.sort_unstable();
    let types = types.iter().map(|t| ident(t));
    for f in functions {
        assert!(
            OUTPUT_SCHEMA.get(&f.return_type).is_some(),
            "entry point `{}` returns `{}`, not an output struct",
            f.name,
            f.return_type
        );
    }
    let module_doc = module_doc(precision)
        .lines()
        .map(|l| format!(" {l}"))
        .map(|line| quote!(#![doc = #line]));
    let functions = functions.iter().map(|f| c_function(f, precision));
    let file = quote! {
        #(#module_doc)*

        use crate::{STATUS_NULL_POINTER, STATUS_OK};
        use #module as gen;
        pub use #module::{#(#types),*};

        #(#functions)*
    };
    let text =
        format_file(file).unwrap_or_else(|err| panic!("generator produced invalid Rust: {err}"));
    format!(
        "// @generated by agile-wrist-codegen {} from {}; do not edit.\n\
         // Rebuilt by `cargo xtask regenerate` (then once more for the C headers, which cbindgen\n\
         // reads from this file).\n\n{text}",
        env!("CARGO_PKG_VERSION"),
        robot.escape_default()
    )
}

/// The C ABI module of the entry points of `params` in `precision`: [`capi_module`] of the
/// model's functions.
///
/// # Errors
/// The error of [`RobotParams::validate`] (naming the field) when `params` is not valid.
pub fn generate_capi(params: &RobotParams, precision: Precision) -> Result<String, ParamsError> {
    let model = model_for(params)?;
    Ok(capi_module(&model.functions, precision, &params.name))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapped_lines_keep_every_word_within_the_width() {
        let text = "a ".repeat(40) + &"word ".repeat(40) + &"x".repeat(100);
        let lines = wrap(&text, 2);
        assert!(lines.len() > 3, "{lines:?}");
        for (i, line) in lines.iter().enumerate() {
            let one_word = line.split_whitespace().count() == 1;
            assert!(line.len() <= DOC_WIDTH || one_word, "{line:?}");
            assert_eq!(line.starts_with("  "), i > 0, "{line:?}");
        }
        let words: Vec<&str> = lines.iter().flat_map(|l| l.split_whitespace()).collect();
        assert_eq!(words, text.split_whitespace().collect::<Vec<_>>());
    }

    /// Every entry point of the model, and nothing else, gets an `extern "C"` function named
    /// for its precision, with one nullable pointer per argument and the output.
    #[test]
    fn every_entry_point_gets_its_c_function_in_both_precisions() {
        let params = RobotParams::agile_wrist();
        let model = model_for(&params).expect("valid robot");
        for precision in [Precision::F64, Precision::F32] {
            let text = generate_capi(&params, precision).expect("valid robot");
            let file = syn::parse_file(&text).expect("the printed module parses");
            let functions: Vec<(String, usize)> = file
                .items
                .iter()
                .filter_map(|item| match item {
                    syn::Item::Fn(f) if f.sig.abi.is_some() => {
                        Some((f.sig.ident.to_string(), f.sig.inputs.len()))
                    }
                    _ => None,
                })
                .collect();
            let expected: Vec<(String, usize)> = model
                .functions
                .iter()
                .map(|f| (c_function_name(&f.name, precision), f.args.len() + 1))
                .collect();
            assert_eq!(functions, expected, "{precision:?}");
        }
        assert_eq!(
            c_function_name("jacobian", Precision::F32),
            "aw_f32_jacobian"
        );
    }
}
