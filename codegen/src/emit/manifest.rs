//! The manifest of the entry points: a `macro_rules!` that hands every entry point (name,
//! batch name, output struct, argument names and lengths) to a callback macro, so that the
//! shells around the generated code (the runtime's batch wrappers, the C ABI, the fixed-cost
//! probe, the benches, the table-driven tests) are written once over the list instead of once
//! per entry point.
//!
//! It is emitted for code that is a module of its own crate ([`MathBackend::StdFeature`], as
//! `agile-wrist-generated`): the macro must be `#[macro_export]`ed to reach other crates, and
//! an exported macro defined in `include!`d code cannot be re-exported by path (rustc's
//! `macro_expanded_macro_exports_accessed_by_absolute_paths`), nor can two `include!`s of one
//! crate export the same name.
//!
//! Code generated from a build script is `include!`d, so it gets no manifest; instead
//! [`standalone_manifest`] is a file of its own, a `macro_rules!` that is not exported, for the
//! build script to write beside the code and for each crate that wants the list (the
//! integrator's library, its tests) to `include!` where it uses it: textually scoped, nothing
//! to re-export.

use crate::ir::{Function, MathBackend, Precision, Schema};

/// The exported (hidden) name of the manifest in `precision`, unique in its crate; the module
/// re-exports it as `for_each_entry_point`.
fn exported_name(precision: Precision) -> String {
    format!("__for_each_entry_point_{}", precision.rust_type())
}

/// The rows of the manifest of `functions`: `(name, name_batch, Output, [arg: len, ...])`, one
/// a line.
fn entries(functions: &[Function]) -> String {
    let mut entries = String::new();
    for f in functions {
        let args: Vec<String> = f
            .args
            .iter()
            .map(|a| format!("{}: {}", a.name, a.len))
            .collect();
        entries.push_str(&format!(
            "            ({name}, {name}_batch, {output}, [{args}])\n",
            name = f.name,
            output = f.return_type,
            args = args.join(", "),
        ));
    }
    entries
}

/// The output structs of the schema, as the manifest lists them.
fn outputs(schema: &Schema) -> String {
    let outputs: Vec<&str> = schema.structs.iter().map(|s| s.name).collect();
    outputs.join(", ")
}

/// The manifest of `functions` in `precision`, as Rust source to append to the formatted
/// file; empty unless `math` is [`MathBackend::StdFeature`] (see the module doc).
pub fn manifest(
    functions: &[Function],
    schema: &Schema,
    precision: Precision,
    math: MathBackend,
) -> String {
    if math != MathBackend::StdFeature {
        return String::new();
    }
    let real = precision.rust_type();
    let name = exported_name(precision);
    let entries = entries(functions);
    format!(
        "\n/// The manifest of the entry points of this module, in the order of this file: \
         `for_each_entry_point!(callback)` or\n\
         /// `for_each_entry_point!(callback {{ extra tokens }})` expands to\n\
         ///\n\
         /// ```text\n\
         /// callback! {{\n\
         ///     {{ extra tokens }} {real}; [OutputStruct, ...];\n\
         ///     (name, name_batch, OutputStruct, [arg: length, ...]) ...\n\
         /// }}\n\
         /// ```\n\
         ///\n\
         /// with the number type, every output struct, and per entry point its name, the name of\n\
         /// its batch form (in the modules `batch*` when the code has batch forms), its output\n\
         /// struct and its arguments (`&[{real}; length]` each). Written from the generator's list\n\
         /// of entry points, so that the code around this module is written once over the list.\n\
         #[doc(hidden)]\n\
         #[macro_export]\n\
         macro_rules! {name} {{\n\
         \x20   ($callback:ident) => {{\n\
         \x20       $crate::{name}! {{ $callback {{}} }}\n\
         \x20   }};\n\
         \x20   ($callback:ident {{ $($extra:tt)* }}) => {{\n\
         \x20       $callback! {{\n\
         \x20           {{ $($extra)* }} {real}; [{outputs}];\n\
         {entries}\
         \x20       }}\n\
         \x20   }};\n\
         }}\n\
         #[doc(inline)]\n\
         pub use crate::{name} as for_each_entry_point;\n",
        outputs = outputs(schema),
    )
}

/// The manifest of `functions` in `precision` as a file of its own for `include!`
/// (`for_each_entry_point!`, not exported, the same expansion as [`manifest`]'s), after
/// `header` (`//` lines).
pub fn standalone_manifest(
    functions: &[Function],
    schema: &Schema,
    precision: Precision,
    header: &str,
) -> String {
    let real = precision.rust_type();
    let entries = entries(functions);
    format!(
        "{header}\
         /// The manifest of the entry points of the code generated beside this file, in the\n\
         /// order of that file: `for_each_entry_point!(callback)` or\n\
         /// `for_each_entry_point!(callback {{ extra tokens }})` expands to\n\
         ///\n\
         /// ```text\n\
         /// callback! {{\n\
         ///     {{ extra tokens }} {real}; [OutputStruct, ...];\n\
         ///     (name, name_batch, OutputStruct, [arg: length, ...]) ...\n\
         /// }}\n\
         /// ```\n\
         ///\n\
         /// (see `agile_wrist_codegen::emit::manifest`). Not exported: `include!` this file where\n\
         /// the list is used.\n\
         #[allow(unused_macros)]\n\
         macro_rules! for_each_entry_point {{\n\
         \x20   ($callback:ident) => {{\n\
         \x20       for_each_entry_point! {{ $callback {{}} }}\n\
         \x20   }};\n\
         \x20   ($callback:ident {{ $($extra:tt)* }}) => {{\n\
         \x20       $callback! {{\n\
         \x20           {{ $($extra)* }} {real}; [{outputs}];\n\
         {entries}\
         \x20       }}\n\
         \x20   }};\n\
         }}\n",
        outputs = outputs(schema),
    )
}
