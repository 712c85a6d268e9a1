//! Emission of straight-line Rust functions from a [`Graph`], with `proc-macro2` + `quote`,
//! formatted with `syn` + `prettyplease`.
//!
//! A function body is the live part of the graph (the nodes reachable from the outputs) in
//! arena order, one `let tN = ...;` per operation with `t0, t1, ...` numbered consecutively.
//! Inputs are read inline as `name[index]` (a constant index into `&[f64; N]`, checked at
//! generation time, so it cannot panic) and constants are inline `f64` literals with a suffix,
//! printed in their shortest round-trip form; negative constants are an explicit unary minus,
//! parenthesised when they are an operand (`t3 * (-0.5f64)`). Constants that are exactly one of
//! `core::f64::consts` are written as that path (which also keeps `clippy::approx_constant`
//! quiet). `sqrt` and `atan2` are calls to the private shims of [`math_shims_for`].
//!
//! Every emitted temporary is used (dead-code elimination is exact), an argument that no live
//! node reads is named `_name`, and a scalar result is the tail expression of the body rather
//! than a `let` returned at once, so the generated code needs no lint allowances.

use std::fmt;
use std::ops::{Add, AddAssign};
use std::str::FromStr;

use proc_macro2::{Group, Ident, Literal, Span, TokenStream, TokenTree};
use quote::{format_ident, quote, ToTokens};

use super::atan2::Atan2;
use super::graph::{Graph, Node, NodeId};

/// A function argument, emitted as `name: &[f64; len]`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Arg {
    /// Parameter name (a Rust identifier, not `tN`, `sqrt` or `atan2`).
    pub name: String,
    /// Length of the array.
    pub len: usize,
    /// One line for the function's `# Arguments` doc section (units, frame, layout).
    pub doc: String,
}

/// The value a generated function returns, built as a literal from nodes of the graph.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Output {
    /// One `f64`.
    Scalar(NodeId),
    /// An array literal `[a, b, ...]` of `f64`.
    Array(Vec<NodeId>),
    /// An array literal of sub-outputs, e.g. `[[f64; 3]; 3]` as a `List` of three `Array`s.
    List(Vec<Output>),
    /// A tuple literal `(a, b, ...)` of sub-outputs.
    Tuple(Vec<Output>),
    /// A struct literal `TypeName { field: value, ... }`; `type_name` may be a path.
    Struct {
        /// The struct type (defined by the caller of the generator).
        type_name: String,
        /// Field names and values, in the order they are written.
        fields: Vec<(String, Output)>,
    },
}

impl Output {
    /// Every node the output refers to, in order of appearance (with repetitions).
    pub fn roots(&self) -> Vec<NodeId> {
        let mut roots = Vec::new();
        self.collect_roots(&mut roots);
        roots
    }

    fn collect_roots(&self, roots: &mut Vec<NodeId>) {
        match self {
            Output::Scalar(id) => roots.push(*id),
            Output::Array(ids) => roots.extend_from_slice(ids),
            Output::List(items) | Output::Tuple(items) => {
                for item in items {
                    item.collect_roots(roots);
                }
            }
            Output::Struct { fields, .. } => {
                for (_, item) in fields {
                    item.collect_roots(roots);
                }
            }
        }
    }
}

/// A function to generate.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Function {
    /// Function name (a Rust identifier).
    pub name: String,
    /// Doc comment, possibly several lines; the arguments and operation counts are appended.
    pub doc: String,
    /// Arguments; `Input { arg, .. }` nodes refer to them by position.
    pub args: Vec<Arg>,
    /// Return type as Rust source, e.g. `f64`, `[[f64; 3]; 3]` or `crate::Kinematics`.
    pub return_type: String,
    /// The returned value.
    pub output: Output,
}

/// Numbers of operations of each kind in emitted code.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Additions and subtractions.
    pub add_sub: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Negations.
    pub neg: usize,
    /// Square roots.
    pub sqrt: usize,
    /// Two-argument arc tangents.
    pub atan2: usize,
}

impl OpCounts {
    /// Column names of [`OpCounts::columns`], for tables of counts.
    pub const COLUMN_NAMES: [&'static str; 7] = [
        "add/sub",
        "mul",
        "div",
        "neg",
        "arithmetic",
        "sqrt",
        "atan2",
    ];

    /// The counts in the order of [`OpCounts::COLUMN_NAMES`].
    pub fn columns(&self) -> [usize; 7] {
        [
            self.add_sub,
            self.mul,
            self.div,
            self.neg,
            self.arithmetic(),
            self.sqrt,
            self.atan2,
        ]
    }

    /// Arithmetic operations: `add_sub + mul + div + neg` (square roots and arc tangents are
    /// counted separately).
    pub fn arithmetic(&self) -> usize {
        self.add_sub + self.mul + self.div + self.neg
    }

    /// Counts one node.
    pub fn record(&mut self, node: &Node) {
        match node {
            Node::Const(_) | Node::Input { .. } => {}
            Node::Add(..) | Node::Sub(..) => self.add_sub += 1,
            Node::Mul(..) => self.mul += 1,
            Node::Div(..) => self.div += 1,
            Node::Neg(_) => self.neg += 1,
            Node::Sqrt(_) => self.sqrt += 1,
            Node::Atan2(..) => self.atan2 += 1,
        }
    }
}

impl fmt::Display for OpCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} add/sub, {} mul, {} div, {} neg, {} sqrt, {} atan2",
            self.add_sub, self.mul, self.div, self.neg, self.sqrt, self.atan2
        )
    }
}

impl Add for OpCounts {
    type Output = OpCounts;
    fn add(self, o: OpCounts) -> OpCounts {
        OpCounts {
            add_sub: self.add_sub + o.add_sub,
            mul: self.mul + o.mul,
            div: self.div + o.div,
            neg: self.neg + o.neg,
            sqrt: self.sqrt + o.sqrt,
            atan2: self.atan2 + o.atan2,
        }
    }
}

impl AddAssign for OpCounts {
    fn add_assign(&mut self, o: OpCounts) {
        *self = *self + o;
    }
}

impl std::iter::Sum for OpCounts {
    fn sum<I: Iterator<Item = OpCounts>>(iter: I) -> OpCounts {
        iter.fold(OpCounts::default(), Add::add)
    }
}

/// Operations among the nodes reachable from `roots` (each shared node counted once).
pub fn count_live(graph: &Graph, roots: impl IntoIterator<Item = NodeId>) -> OpCounts {
    let live = graph.live_nodes(roots);
    let mut counts = OpCounts::default();
    for (node, _) in graph.nodes().iter().zip(&live).filter(|(_, &l)| l) {
        counts.record(node);
    }
    counts
}

/// Operations of the code emitted for `output`: only live nodes, each shared node once.
pub fn count_ops(graph: &Graph, output: &Output) -> OpCounts {
    count_live(graph, output.roots())
}

/// Where the implementations of `sqrt` and `atan2` come from in generated code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MathBackend {
    /// `f64::sqrt` / `f64::atan2` (requires `std`).
    Std,
    /// `::libm::sqrt` / `::libm::atan2` (requires a `libm` dependency).
    Libm,
    /// `std` under `#[cfg(feature = "std")]`, `libm` otherwise: for a `#![no_std]` crate with
    /// `extern crate std` under its `std` feature and a `libm` dependency.
    StdFeature,
}

/// The floating-point type of generated code.
///
/// `F32` code is the same graph with every constant rounded once, at generation, from its
/// `f64` value (`value as f32`), `f32` literals and arguments, and the `f32` math functions
/// (`f32::sqrt`, `libm::sqrtf`, ...): nothing is promoted to `f64`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Precision {
    /// `f64` throughout (the default).
    #[default]
    F64,
    /// `f32` throughout.
    F32,
}

impl Precision {
    /// The Rust type: `f64` or `f32`.
    pub fn rust_type(self) -> &'static str {
        match self {
            Precision::F64 => "f64",
            Precision::F32 => "f32",
        }
    }

    fn ident(self) -> Ident {
        Ident::new(self.rust_type(), Span::call_site())
    }
}

/// `tokens` with every `f64` identifier replaced by the type of `precision` (inside groups too;
/// literals and doc strings are left alone): the output types, written once with `f64`, for
/// `f32` code.
pub fn retype(tokens: TokenStream, precision: Precision) -> TokenStream {
    if precision == Precision::F64 {
        return tokens;
    }
    tokens
        .into_iter()
        .map(|tree| match tree {
            TokenTree::Ident(i) if i == "f64" => TokenTree::Ident(Ident::new("f32", i.span())),
            TokenTree::Group(g) => {
                let mut group = Group::new(g.delimiter(), retype(g.stream(), precision));
                group.set_span(g.span());
                TokenTree::Group(group)
            }
            other => other,
        })
        .collect()
}

/// The `sqrt` and `atan2` shims for `backend`, with the platform's `atan2`. Emit it only if
/// the code uses both, otherwise use [`math_shims_for`], which leaves out unused (dead-code)
/// shims.
pub fn math_shims(backend: MathBackend) -> TokenStream {
    math_shims_for(
        backend,
        &OpCounts {
            sqrt: 1,
            atan2: 1,
            ..OpCounts::default()
        },
    )
}

/// The private `#[inline(always)]` shims `fn sqrt(x: f64) -> f64` and
/// `fn atan2(y: f64, x: f64) -> f64` (the platform's) that `used` needs (pass the sum of the
/// counts of every function of the generated module).
pub fn math_shims_for(backend: MathBackend, used: &OpCounts) -> TokenStream {
    math_shims_in(backend, Atan2::Platform, used, Precision::F64)
}

/// [`math_shims_for`] with the choice of `atan2` and in `precision`. For `f32`,
/// `fn sqrt(x: f32) -> f32` over `f32::sqrt` or `libm::sqrtf`, and `atan2` over `f32::atan2`
/// or `libm::atan2f`. With [`Atan2::BranchFree`], `atan2` is the public branch-free function
/// of [`super::atan2::rust_function`], the same with or without `std`.
pub fn math_shims_in(
    backend: MathBackend,
    atan2: Atan2,
    used: &OpCounts,
    precision: Precision,
) -> TokenStream {
    let real = precision.ident();
    let (libm_sqrt, libm_atan2) = match precision {
        Precision::F64 => (quote!(::libm::sqrt(x)), quote!(::libm::atan2(y, x))),
        Precision::F32 => (quote!(::libm::sqrtf(x)), quote!(::libm::atan2f(y, x))),
    };
    let std_sqrt = quote!(#real::sqrt(x));
    let std_atan2 = quote!(#real::atan2(y, x));
    let sqrt_shim = |body: &TokenStream, cfg: TokenStream| {
        quote! {
            /// Square root through the selected math backend.
            #cfg
            #[inline(always)]
            fn sqrt(x: #real) -> #real {
                #body
            }
        }
    };
    let atan2_shim = |body: &TokenStream, cfg: TokenStream| {
        quote! {
            /// Four-quadrant arc tangent of `y / x`, in radians, through the selected math backend.
            #cfg
            #[inline(always)]
            fn atan2(y: #real, x: #real) -> #real {
                #body
            }
        }
    };
    let with_std = quote!(#[cfg(feature = "std")]);
    let without_std = quote!(#[cfg(not(feature = "std"))]);
    let mut tokens = TokenStream::new();
    if used.sqrt > 0 {
        tokens.extend(match backend {
            MathBackend::Std => sqrt_shim(&std_sqrt, quote!()),
            MathBackend::Libm => sqrt_shim(&libm_sqrt, quote!()),
            MathBackend::StdFeature => {
                let mut t = sqrt_shim(&std_sqrt, with_std.clone());
                t.extend(sqrt_shim(&libm_sqrt, without_std.clone()));
                t
            }
        });
    }
    if used.atan2 > 0 && atan2 == Atan2::BranchFree {
        tokens.extend(super::atan2::rust_function(precision));
    } else if used.atan2 > 0 {
        tokens.extend(match backend {
            MathBackend::Std => atan2_shim(&std_atan2, quote!()),
            MathBackend::Libm => atan2_shim(&libm_atan2, quote!()),
            MathBackend::StdFeature => {
                let mut t = atan2_shim(&std_atan2, with_std);
                t.extend(atan2_shim(&libm_atan2, without_std));
                t
            }
        });
    }
    tokens
}

/// Why a [`Function`] cannot be emitted. Generated code is ours, so each is a generator bug.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum EmitError {
    /// A name is not a usable Rust identifier.
    #[error("function `{function}`: {what} `{name}` is not a valid identifier")]
    InvalidName {
        /// The function being emitted.
        function: String,
        /// What the name is for (function, argument, field, ...).
        what: &'static str,
        /// The offending name.
        name: String,
    },
    /// An argument name is reserved (`tN` temporaries, the `sqrt`/`atan2` shims) or repeated.
    #[error("function `{function}`: argument name `{name}` is reserved or used twice")]
    ReservedName {
        /// The function being emitted.
        function: String,
        /// The offending name.
        name: String,
    },
    /// A type (return type or struct type name) does not parse.
    #[error("function `{function}`: `{text}` is not a valid Rust type: {message}")]
    InvalidType {
        /// The function being emitted.
        function: String,
        /// The text that failed to parse.
        text: String,
        /// The parser's message.
        message: String,
    },
    /// An output refers to a node that is not in the graph.
    #[error("function `{function}`: output node {node} is not in the graph")]
    UnknownNode {
        /// The function being emitted.
        function: String,
        /// The offending node.
        node: NodeId,
    },
    /// An input node reads an argument the function does not have.
    #[error(
        "function `{function}`: input node {node} reads argument {arg}, but there are {count}"
    )]
    UnknownArgument {
        /// The function being emitted.
        function: String,
        /// The input node.
        node: NodeId,
        /// Its argument number.
        arg: u16,
        /// Number of arguments of the function.
        count: usize,
    },
    /// An input node reads past the end of its argument array.
    #[error(
        "function `{function}`: input node {node} reads `{name}[{index}]`, but `{name}` has \
         length {len}"
    )]
    IndexOutOfRange {
        /// The function being emitted.
        function: String,
        /// The input node.
        node: NodeId,
        /// Argument name.
        name: String,
        /// Element read.
        index: u16,
        /// Length of the argument.
        len: usize,
    },
}

/// Emits `f` as `#[inline] pub fn name(args...) -> ReturnType { ... }` and returns the tokens
/// with the operation counts of its body.
///
/// # Panics
/// If `f` is inconsistent with `graph` or has invalid names (see [`EmitError`]); use
/// [`try_emit_function`] to get the error instead.
pub fn emit_function(graph: &Graph, f: &Function) -> (TokenStream, OpCounts) {
    match try_emit_function(graph, f) {
        Ok(result) => result,
        Err(e) => panic!("emit_function: {e}"),
    }
}

/// Like [`emit_function`], with an error instead of a panic.
pub fn try_emit_function(
    graph: &Graph,
    f: &Function,
) -> Result<(TokenStream, OpCounts), EmitError> {
    try_emit_function_in(graph, f, Precision::F64)
}

/// [`emit_function`] in `precision`: arguments `&[f32; N]`, constants rounded to `f32` and
/// written as `f32` literals, and `f64` in the return type read as `f32` ([`retype`]).
///
/// # Panics
/// Like [`emit_function`].
pub fn emit_function_in(
    graph: &Graph,
    f: &Function,
    precision: Precision,
) -> (TokenStream, OpCounts) {
    match try_emit_function_in(graph, f, precision) {
        Ok(result) => result,
        Err(e) => panic!("emit_function: {e}"),
    }
}

/// Like [`emit_function_in`], with an error instead of a panic.
pub fn try_emit_function_in(
    graph: &Graph,
    f: &Function,
    precision: Precision,
) -> Result<(TokenStream, OpCounts), EmitError> {
    let name = ident(&f.name, "function name", &f.name)?;
    let arg_names = check_args(f)?;
    let return_type = retype(
        parse_type(&f.return_type, f)?.into_token_stream(),
        precision,
    );
    let real = precision.ident();

    let roots = f.output.roots();
    if let Some(&node) = roots.iter().find(|id| id.index() >= graph.len()) {
        return Err(EmitError::UnknownNode {
            function: f.name.clone(),
            node,
        });
    }
    let live = graph.live_nodes(roots.iter().copied());

    let mut emitter = Emitter {
        graph,
        arg_names: &arg_names,
        temps: vec![None; graph.len()],
        precision,
    };
    let mut arg_used = vec![false; f.args.len()];
    let mut counts = OpCounts::default();
    let mut lets: Vec<(Ident, TokenStream)> = Vec::new();
    for id in graph.ids().filter(|id| live[id.index()]) {
        let node = graph.node(id);
        counts.record(&node);
        match node {
            Node::Const(_) => {}
            Node::Input { arg, index } => {
                let a = f
                    .args
                    .get(usize::from(arg))
                    .ok_or(EmitError::UnknownArgument {
                        function: f.name.clone(),
                        node: id,
                        arg,
                        count: f.args.len(),
                    })?;
                if usize::from(index) >= a.len {
                    return Err(EmitError::IndexOutOfRange {
                        function: f.name.clone(),
                        node: id,
                        name: a.name.clone(),
                        index,
                        len: a.len,
                    });
                }
                arg_used[usize::from(arg)] = true;
            }
            _ => {
                let expr = emitter.operation(id);
                let temp = format_ident!("t{}", lets.len());
                emitter.temps[id.index()] = Some(temp.clone());
                lets.push((temp, expr));
            }
        }
    }

    // A scalar result computed by the last `let` is the tail expression itself
    // (`let t9 = ...; t9` would trip `clippy::let_and_return`).
    let tail = match &f.output {
        Output::Scalar(id) if emitter.temps[id.index()].is_some() => match lets.pop() {
            Some((_, expr)) => expr,
            None => emitter.output(&f.output, f)?,
        },
        output => emitter.output(output, f)?,
    };
    let statements = lets.iter().map(|(t, e)| quote!(let #t = #e;));

    let params = f
        .args
        .iter()
        .zip(&arg_names)
        .zip(&arg_used)
        .map(|((a, n), &used)| {
            let n = if used {
                n.clone()
            } else {
                format_ident!("_{}", n)
            };
            let len = Literal::usize_unsuffixed(a.len);
            quote!(#n: &[#real; #len])
        });
    let docs = doc_lines(f, &counts)
        .into_iter()
        .map(|line| quote!(#[doc = #line]));
    let tokens = quote! {
        #(#docs)*
        #[inline]
        pub fn #name(#(#params),*) -> #return_type {
            #(#statements)*
            #tail
        }
    };
    Ok((tokens, counts))
}

/// Formats a generated file: `syn` parses the tokens, `prettyplease` prints them, with one
/// blank line between top-level items (and after the inner attributes).
///
/// An error means the generator produced invalid Rust, which is a bug of the generator; the
/// message of the `syn::Error` says what did not parse.
pub fn format_file(tokens: TokenStream) -> Result<String, syn::Error> {
    let mut file = syn::parse2::<syn::File>(tokens)?;
    let items = std::mem::take(&mut file.items);
    let mut out = prettyplease::unparse(&file);
    let mut single = syn::parse_file("")?;
    for item in items {
        if !out.is_empty() {
            out.push('\n');
        }
        single.items = vec![item];
        out.push_str(&prettyplease::unparse(&single));
    }
    Ok(out)
}

/// The tokens of a constant as written in generated code, without parentheses:
/// `0.5f64`, `-2.0f64`, `::core::f64::consts::FRAC_1_SQRT_2`.
///
/// # Panics
/// If `value` is not finite.
pub fn constant_tokens(value: f64) -> TokenStream {
    assert!(
        value.is_finite(),
        "constant_tokens: non-finite constant {value:?}"
    );
    let magnitude = magnitude_tokens(value.abs());
    if value.is_sign_negative() && value != 0.0 {
        quote!(-#magnitude)
    } else {
        magnitude
    }
}

/// The saturating factor of the model (`model::angle`): the largest power of two of the
/// scalar type, 2^1023 in `f64`. Its only role is to make `SATURATION * x` overflow for any
/// `x` that is not tiny, so in `f32` it is 2^127, the largest power of two there, and the
/// same argument holds with f32's ulp of pi (2.4e-7) in place of f64's.
pub const SATURATION: f64 = f64::from_bits(0x7fe0_0000_0000_0000); // 2^1023

/// A constant of the graph rounded once to `f32` (`value as f32`), except [`SATURATION`],
/// which becomes the largest power of two of `f32`, 2^127. The one rounding every f32
/// backend (Rust, C, the tests' f32 evaluator) uses.
///
/// ```
/// use agile_wrist_codegen::expr::emit::{f32_constant, SATURATION};
/// assert_eq!(f32_constant(0.1), 0.1f32);
/// assert_eq!(f32_constant(-SATURATION), -2f32.powi(127));
/// ```
pub fn f32_constant(value: f64) -> f32 {
    if value.abs() == SATURATION {
        return (2f32.powi(127)).copysign(value as f32);
    }
    value as f32
}

/// [`constant_tokens`] in `precision`: for `f32`, the value rounded once from `f64`
/// ([`f32_constant`]) and written as `0.5f32` or a `core::f32::consts` path.
///
/// # Panics
/// If `value` is not finite, or overflows `f32`.
pub fn constant_tokens_in(value: f64, precision: Precision) -> TokenStream {
    match precision {
        Precision::F64 => constant_tokens(value),
        Precision::F32 => {
            let single = f32_constant(value);
            assert!(
                single.is_finite(),
                "constant_tokens_in: constant {value:?} is not finite in f32"
            );
            let magnitude = magnitude_tokens_f32(single.abs());
            if single.is_sign_negative() && single != 0.0 {
                quote!(-#magnitude)
            } else {
                magnitude
            }
        }
    }
}

/// `core::f32::consts` that `clippy::approx_constant` recognises, by name.
const NAMED_CONSTANTS_F32: [(f32, &str); 19] = [
    (core::f32::consts::E, "E"),
    (core::f32::consts::FRAC_1_PI, "FRAC_1_PI"),
    (core::f32::consts::FRAC_1_SQRT_2, "FRAC_1_SQRT_2"),
    (core::f32::consts::FRAC_2_PI, "FRAC_2_PI"),
    (core::f32::consts::FRAC_2_SQRT_PI, "FRAC_2_SQRT_PI"),
    (core::f32::consts::FRAC_PI_2, "FRAC_PI_2"),
    (core::f32::consts::FRAC_PI_3, "FRAC_PI_3"),
    (core::f32::consts::FRAC_PI_4, "FRAC_PI_4"),
    (core::f32::consts::FRAC_PI_6, "FRAC_PI_6"),
    (core::f32::consts::FRAC_PI_8, "FRAC_PI_8"),
    (core::f32::consts::LN_10, "LN_10"),
    (core::f32::consts::LN_2, "LN_2"),
    (core::f32::consts::LOG10_2, "LOG10_2"),
    (core::f32::consts::LOG10_E, "LOG10_E"),
    (core::f32::consts::LOG2_10, "LOG2_10"),
    (core::f32::consts::LOG2_E, "LOG2_E"),
    (core::f32::consts::PI, "PI"),
    (core::f32::consts::SQRT_2, "SQRT_2"),
    (core::f32::consts::TAU, "TAU"),
];

/// A non-negative finite `f32`: a `core::f32::consts` path or a suffixed literal in shortest
/// round-trip form.
fn magnitude_tokens_f32(magnitude: f32) -> TokenStream {
    if let Some((_, name)) = NAMED_CONSTANTS_F32
        .iter()
        .find(|(c, _)| c.to_bits() == magnitude.to_bits())
    {
        let name = Ident::new(name, Span::call_site());
        return quote!(::core::f32::consts::#name);
    }
    let literal = Literal::from_str(&format!("{magnitude:?}f32"))
        .unwrap_or_else(|_| Literal::f32_suffixed(magnitude));
    quote!(#literal)
}

/// `core::f64::consts` that `clippy::approx_constant` recognises, by name.
const NAMED_CONSTANTS: [(f64, &str); 19] = [
    (core::f64::consts::E, "E"),
    (core::f64::consts::FRAC_1_PI, "FRAC_1_PI"),
    (core::f64::consts::FRAC_1_SQRT_2, "FRAC_1_SQRT_2"),
    (core::f64::consts::FRAC_2_PI, "FRAC_2_PI"),
    (core::f64::consts::FRAC_2_SQRT_PI, "FRAC_2_SQRT_PI"),
    (core::f64::consts::FRAC_PI_2, "FRAC_PI_2"),
    (core::f64::consts::FRAC_PI_3, "FRAC_PI_3"),
    (core::f64::consts::FRAC_PI_4, "FRAC_PI_4"),
    (core::f64::consts::FRAC_PI_6, "FRAC_PI_6"),
    (core::f64::consts::FRAC_PI_8, "FRAC_PI_8"),
    (core::f64::consts::LN_10, "LN_10"),
    (core::f64::consts::LN_2, "LN_2"),
    (core::f64::consts::LOG10_2, "LOG10_2"),
    (core::f64::consts::LOG10_E, "LOG10_E"),
    (core::f64::consts::LOG2_10, "LOG2_10"),
    (core::f64::consts::LOG2_E, "LOG2_E"),
    (core::f64::consts::PI, "PI"),
    (core::f64::consts::SQRT_2, "SQRT_2"),
    (core::f64::consts::TAU, "TAU"),
];

/// A non-negative finite constant: a `core::f64::consts` path or a suffixed literal in
/// shortest round-trip form (`{:?}` of `f64`).
fn magnitude_tokens(magnitude: f64) -> TokenStream {
    if let Some((_, name)) = NAMED_CONSTANTS
        .iter()
        .find(|(c, _)| c.to_bits() == magnitude.to_bits())
    {
        let name = Ident::new(name, Span::call_site());
        return quote!(::core::f64::consts::#name);
    }
    // `{:?}` is the shortest representation that round-trips, and always a valid float
    // literal (`1.0`, `0.1`, `1e-7`, `1e21`); the fallback is only a safety net.
    let literal = Literal::from_str(&format!("{magnitude:?}f64"))
        .unwrap_or_else(|_| Literal::f64_suffixed(magnitude));
    quote!(#literal)
}

/// Validates argument names; returns them as identifiers.
fn check_args(f: &Function) -> Result<Vec<Ident>, EmitError> {
    let mut names: Vec<Ident> = Vec::with_capacity(f.args.len());
    for a in &f.args {
        let is_temp = a.name.len() > 1
            && a.name.starts_with('t')
            && a.name[1..].bytes().all(|b| b.is_ascii_digit());
        let reserved = is_temp || a.name == "sqrt" || a.name == "atan2";
        if reserved || names.iter().any(|n| *n == a.name) {
            return Err(EmitError::ReservedName {
                function: f.name.clone(),
                name: a.name.clone(),
            });
        }
        names.push(ident(&a.name, "argument name", &f.name)?);
    }
    Ok(names)
}

fn ident(name: &str, what: &'static str, function: &str) -> Result<Ident, EmitError> {
    syn::parse_str::<Ident>(name).map_err(|_| EmitError::InvalidName {
        function: function.to_owned(),
        what,
        name: name.to_owned(),
    })
}

fn parse_type(text: &str, f: &Function) -> Result<syn::Type, EmitError> {
    syn::parse_str::<syn::Type>(text).map_err(|e| EmitError::InvalidType {
        function: f.name.clone(),
        text: text.to_owned(),
        message: e.to_string(),
    })
}

/// The doc comment lines (each emitted as `#[doc = line]`, i.e. `///line`).
fn doc_lines(f: &Function, counts: &OpCounts) -> Vec<String> {
    let with_space = |line: &str| {
        if line.is_empty() {
            String::new()
        } else {
            format!(" {line}")
        }
    };
    let mut lines: Vec<String> = f.doc.lines().map(|l| with_space(l.trim_end())).collect();
    if !f.args.is_empty() {
        if !lines.is_empty() {
            lines.push(String::new());
        }
        lines.push(" # Arguments".to_owned());
        lines.push(String::new());
        for a in &f.args {
            lines.push(with_space(&format!("- `{}`: {}", a.name, a.doc.trim())));
        }
    }
    if !lines.is_empty() {
        lines.push(String::new());
    }
    lines.push(format!(
        " Operation count: {counts} ({} arithmetic).",
        counts.arithmetic()
    ));
    lines
}

/// Where an atom is written: as an operand of an infix operator (negative constants need
/// parentheses) or on its own (a call argument, a list element, the tail expression).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Position {
    Operand,
    Alone,
}

struct Emitter<'a> {
    graph: &'a Graph,
    arg_names: &'a [Ident],
    /// The temporary holding each emitted operation.
    temps: Vec<Option<Ident>>,
    /// The type of every number.
    precision: Precision,
}

impl Emitter<'_> {
    /// A node as an atom: its temporary, `name[index]` or a constant.
    fn atom(&self, id: NodeId, position: Position) -> TokenStream {
        if let Some(t) = &self.temps[id.index()] {
            return quote!(#t);
        }
        match self.graph.node(id) {
            Node::Input { arg, index } => {
                let name = &self.arg_names[usize::from(arg)];
                let index = Literal::usize_unsuffixed(usize::from(index));
                quote!(#name[#index])
            }
            Node::Const(c) => {
                let value = c.value();
                let tokens = constant_tokens_in(value, self.precision);
                if position == Position::Operand && value < 0.0 {
                    quote!((#tokens))
                } else {
                    tokens
                }
            }
            // Operations are emitted in arena order, so their temporaries exist already.
            other => unreachable!("emit: operation {other:?} used before its definition"),
        }
    }

    /// The right-hand side of the `let` of operation `id`.
    fn operation(&self, id: NodeId) -> TokenStream {
        let op = |id: NodeId| self.atom(id, Position::Operand);
        let alone = |id: NodeId| self.atom(id, Position::Alone);
        match self.graph.node(id) {
            Node::Add(a, b) => {
                let (a, b) = (op(a), op(b));
                quote!(#a + #b)
            }
            Node::Sub(a, b) => {
                let (a, b) = (op(a), op(b));
                quote!(#a - #b)
            }
            Node::Mul(a, b) => {
                let (a, b) = (op(a), op(b));
                quote!(#a * #b)
            }
            Node::Div(a, b) => {
                let (a, b) = (op(a), op(b));
                quote!(#a / #b)
            }
            Node::Neg(a) => {
                let a = op(a);
                quote!(-#a)
            }
            Node::Sqrt(a) => {
                let a = alone(a);
                quote!(sqrt(#a))
            }
            Node::Atan2(y, x) => {
                let (y, x) = (alone(y), alone(x));
                quote!(atan2(#y, #x))
            }
            Node::Const(_) | Node::Input { .. } => alone(id),
        }
    }

    /// The returned literal.
    fn output(&self, output: &Output, f: &Function) -> Result<TokenStream, EmitError> {
        Ok(match output {
            Output::Scalar(id) => self.atom(*id, Position::Alone),
            Output::Array(ids) => {
                let items = ids.iter().map(|&id| self.atom(id, Position::Alone));
                quote!([#(#items),*])
            }
            Output::List(items) => {
                let items = items
                    .iter()
                    .map(|o| self.output(o, f))
                    .collect::<Result<Vec<_>, _>>()?;
                quote!([#(#items),*])
            }
            Output::Tuple(items) => {
                let items = items
                    .iter()
                    .map(|o| self.output(o, f))
                    .collect::<Result<Vec<_>, _>>()?;
                quote!((#(#items,)*))
            }
            Output::Struct { type_name, fields } => {
                let path =
                    syn::parse_str::<syn::Path>(type_name).map_err(|e| EmitError::InvalidType {
                        function: f.name.clone(),
                        text: type_name.clone(),
                        message: e.to_string(),
                    })?;
                let fields = fields
                    .iter()
                    .map(|(name, o)| {
                        let name = ident(name, "field name", &f.name)?;
                        let value = self.output(o, f)?;
                        Ok(quote!(#name: #value))
                    })
                    .collect::<Result<Vec<_>, EmitError>>()?;
                quote!(#path { #(#fields),* })
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::sym::{Builder, Vec3};

    fn arg(name: &str, len: usize) -> Arg {
        Arg {
            name: name.to_owned(),
            len,
            doc: format!("test argument `{name}`"),
        }
    }

    fn function(name: &str, args: Vec<Arg>, return_type: &str, output: Output) -> Function {
        Function {
            name: name.to_owned(),
            doc: format!("Test function `{name}`.\n\nSecond paragraph."),
            args,
            return_type: return_type.to_owned(),
            output,
        }
    }

    /// `q = [y, x]`, `k = [k]`: returns `(r, angle, [k r, -k, x - y])` in a struct.
    fn sample() -> (Graph, Function) {
        let b = Builder::new();
        let [y, x] = b.inputs::<2>(0);
        let [k] = b.inputs::<1>(1);
        let r = (x.square() + y.square()).sqrt();
        let angle = y.atan2(x);
        // Dead code: never reaches an output.
        let _unused = (x * 3.0 + k) / y;
        let v = Vec3::new(k * r, -k, x - y) * 0.5;
        let output = Output::Struct {
            type_name: "Polar".to_owned(),
            fields: vec![
                ("r".to_owned(), r.to_output()),
                ("angle".to_owned(), angle.to_output()),
                ("v".to_owned(), v.to_output()),
            ],
        };
        let f = function("polar", vec![arg("q", 2), arg("k", 1)], "Polar", output);
        (b.into_graph(), f)
    }

    fn emit_text(graph: &Graph, f: &Function, backend: MathBackend) -> String {
        let (tokens, counts) = emit_function(graph, f);
        let mut file = math_shims_for(backend, &counts);
        file.extend(tokens);
        format_file(file).unwrap()
    }

    /// Words of the text (identifiers and keywords), for lexical checks.
    fn words(text: &str) -> Vec<&str> {
        text.split(|c: char| !(c.is_alphanumeric() || c == '_'))
            .filter(|w| !w.is_empty())
            .collect()
    }

    #[test]
    fn emitted_function_parses_and_is_deterministic() {
        let (g, f) = sample();
        let text = emit_text(&g, &f, MathBackend::Std);
        syn::parse_file(&text).unwrap();
        // Same graph, and a graph built again from scratch: byte-identical text.
        assert_eq!(text, emit_text(&g, &f, MathBackend::Std));
        let (g2, f2) = sample();
        assert_eq!(text, emit_text(&g2, &f2, MathBackend::Std));
        println!("{text}");
        assert!(text.contains("#[inline]\npub fn polar(q: &[f64; 2], k: &[f64; 1]) -> Polar {"));
        assert!(text.contains("/// Test function `polar`."));
        assert!(text.contains("/// - `q`: test argument `q`"));
        assert!(text.contains("sqrt(t2)"), "{text}");
        assert!(text.contains("atan2(q[0], q[1])"), "{text}");
        assert!(
            text.contains(concat!(
                "    Polar {\n        r: t3,\n        angle: t4,\n",
                "        v: [t7, t8, t9],\n    }\n}"
            )),
            "{text}"
        );
        assert!(
            text.contains("}\n\n/// Four-quadrant"),
            "blank line between items:\n{text}"
        );
    }

    #[test]
    fn dead_code_is_not_emitted_and_not_counted() {
        let (g, f) = sample();
        let (tokens, counts) = emit_function(&g, &f);
        let text = format_file(tokens).unwrap();
        assert!(!text.contains("3.0f64"), "dead `x * 3` emitted:\n{text}");
        assert!(!text.contains(" / "), "dead division emitted:\n{text}");
        // Live: x^2, y^2, sum, sqrt, atan2, k r, x - y, 0.5 (k r), -0.5 k, 0.5 (x - y).
        let expected = OpCounts {
            add_sub: 2,
            mul: 6,
            div: 0,
            neg: 0,
            sqrt: 1,
            atan2: 1,
        };
        assert_eq!(counts, expected, "{counts}");
        assert_eq!(count_ops(&g, &f.output), expected);
        assert_eq!(counts.arithmetic(), 8);
        assert!(text.contains(
            "Operation count: 2 add/sub, 6 mul, 0 div, 0 neg, 1 sqrt, 1 atan2 (8 arithmetic)."
        ));
        // The graph has more operations than the live part.
        let all = count_live(&g, g.ids());
        assert!(all.div == 1 && all.mul > counts.mul, "{all}");
    }

    #[test]
    fn temporaries_are_consecutive_and_each_is_used() {
        let (g, f) = sample();
        let text = emit_text(&g, &f, MathBackend::Std);
        let w = words(&text);
        let mut n = 0;
        while text.contains(&format!("let t{n} = ")) {
            let name = format!("t{n}");
            let uses = w.iter().filter(|x| **x == name).count();
            assert!(uses >= 2, "{name} is defined but never used:\n{text}");
            n += 1;
        }
        assert_eq!(n, count_ops(&g, &f.output).arithmetic() + 2);
        assert!(
            !text.contains(&format!("t{n}")),
            "gap in numbering:\n{text}"
        );
    }

    #[test]
    fn emitted_code_has_no_loops_or_panics() {
        let (g, f) = sample();
        let text = emit_text(&g, &f, MathBackend::StdFeature);
        for word in words(&text) {
            assert!(
                !matches!(
                    word,
                    "for" | "while" | "loop" | "unwrap" | "expect" | "panic" | "unsafe" | "allow"
                ),
                "`{word}` in emitted code:\n{text}"
            );
        }
    }

    #[test]
    fn constants_print_with_suffix_in_shortest_round_trip_form() {
        for v in [
            0.5,
            1.0,
            0.1,
            1e-7,
            1e21,
            123.456,
            5e-324,
            0.9659258262890683,
            f64::MAX,
        ] {
            let text = constant_tokens(v).to_string();
            let digits = text.strip_suffix("f64").unwrap();
            assert_eq!(
                digits.parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{text}"
            );
            assert_eq!(digits, format!("{v:?}"));
        }
        assert_eq!(
            constant_tokens(core::f64::consts::FRAC_1_SQRT_2).to_string(),
            ":: core :: f64 :: consts :: FRAC_1_SQRT_2"
        );
        assert_eq!(constant_tokens(-2.0).to_string(), "- 2.0f64");
        assert_eq!(constant_tokens(0.0).to_string(), "0.0f64");
    }

    #[test]
    fn negative_constants_are_parenthesised_operands() {
        let b = Builder::new();
        let [x] = b.inputs::<1>(0);
        let y = (x * -0.5) * x;
        let q = x * core::f64::consts::FRAC_1_SQRT_2 - 0.5;
        let p = x * -core::f64::consts::PI;
        let f = function(
            "f",
            vec![arg("x", 1)],
            "[f64; 5]",
            Output::Array(vec![y.id(), q.id(), p.id(), b.constant(-0.25).id(), x.id()]),
        );
        let g = b.into_graph();
        let text = emit_text(&g, &f, MathBackend::Std);
        assert!(text.contains("(-0.5f64) * x[0]"), "{text}");
        assert!(
            text.contains("::core::f64::consts::FRAC_1_SQRT_2 * x[0]"),
            "{text}"
        );
        assert!(text.contains("(-::core::f64::consts::PI) * x[0]"), "{text}");
        assert!(text.contains("t2 - 0.5f64"), "{text}");
        assert!(text.contains("[t1, t3, t4, -0.25f64, x[0]]"), "{text}");
    }

    #[test]
    fn outputs_that_are_inputs_or_constants_work() {
        let b = Builder::new();
        let [x, _] = b.inputs::<2>(0);
        let (x, c) = (x.to_output(), b.constant(2.0).to_output());
        let g = b.into_graph();
        let f = function("pick", vec![arg("a", 2), arg("z", 3)], "f64", x);
        let text = emit_text(&g, &f, MathBackend::Std);
        assert!(
            text.contains("pub fn pick(a: &[f64; 2], _z: &[f64; 3]) -> f64 {\n    a[0]\n}"),
            "{text}"
        );
        let f = function("two", vec![arg("a", 2)], "f64", c);
        let (tokens, counts) = emit_function(&g, &f);
        assert_eq!(counts, OpCounts::default());
        let text = format_file(tokens).unwrap();
        assert!(
            text.contains("pub fn two(_a: &[f64; 2]) -> f64 {\n    2.0f64\n}"),
            "{text}"
        );
        assert!(text.contains("/// Operation count: 0 add/sub"), "{text}");
    }

    #[test]
    fn scalar_output_is_the_tail_expression() {
        let b = Builder::new();
        let [x, y] = b.inputs::<2>(0);
        let e = ((x + y) * x).to_output();
        let g = b.into_graph();
        let f = function("s", vec![arg("a", 2)], "f64", e);
        let text = emit_text(&g, &f, MathBackend::Std);
        assert!(
            text.contains("    let t0 = a[0] + a[1];\n    a[0] * t0\n}"),
            "{text}"
        );
    }

    #[test]
    fn nested_lists_and_tuples() {
        let b = Builder::new();
        let [x, y] = b.inputs::<2>(0);
        let m = crate::expr::sym::Mat3::rz_cs(x, y);
        let g = b.graph().clone();
        let f = function(
            "m",
            vec![arg("cs", 2)],
            "([[f64; 3]; 3], f64)",
            Output::Tuple(vec![m.to_output(), x.to_output()]),
        );
        let text = emit_text(&g, &f, MathBackend::Std);
        assert!(text.contains("let t0 = -cs[1];"), "{text}");
        assert!(
            text.contains("[cs[0], cs[1], 0.0f64], [t0, cs[0], 0.0f64], [0.0f64, 0.0f64, 1.0f64]"),
            "{text}"
        );
        syn::parse_file(&text).unwrap();
    }

    #[test]
    fn math_shims_per_backend() {
        let both = OpCounts {
            sqrt: 2,
            atan2: 1,
            ..OpCounts::default()
        };
        let std = format_file(math_shims(MathBackend::Std)).unwrap();
        assert!(
            std.contains("fn sqrt(x: f64) -> f64 {\n    f64::sqrt(x)\n}"),
            "{std}"
        );
        assert!(std.contains("fn atan2(y: f64, x: f64) -> f64 {\n    f64::atan2(y, x)\n}"));
        assert!(std.contains("#[inline(always)]"));
        let libm = format_file(math_shims_for(MathBackend::Libm, &both)).unwrap();
        assert!(libm.contains("::libm::sqrt(x)") && libm.contains("::libm::atan2(y, x)"));
        assert!(!libm.contains("f64::sqrt"));
        let feature = format_file(math_shims_for(MathBackend::StdFeature, &both)).unwrap();
        assert_eq!(
            feature.matches("#[cfg(feature = \"std\")]").count(),
            2,
            "{feature}"
        );
        assert_eq!(feature.matches("#[cfg(not(feature = \"std\"))]").count(), 2);
        let only_sqrt = OpCounts {
            sqrt: 1,
            ..OpCounts::default()
        };
        let text = format_file(math_shims_for(MathBackend::Std, &only_sqrt)).unwrap();
        assert!(
            text.contains("fn sqrt") && !text.contains("fn atan2"),
            "{text}"
        );
        assert!(math_shims_for(MathBackend::Std, &OpCounts::default()).is_empty());
    }

    #[test]
    fn counts_display_and_sum() {
        let a = OpCounts {
            add_sub: 12,
            mul: 30,
            div: 1,
            neg: 2,
            sqrt: 1,
            atan2: 0,
        };
        assert_eq!(
            a.to_string(),
            "12 add/sub, 30 mul, 1 div, 2 neg, 1 sqrt, 0 atan2"
        );
        assert_eq!(a.arithmetic(), 45);
        let total: OpCounts = [a, a].into_iter().sum();
        assert_eq!(total.mul, 60);
    }

    #[test]
    fn inconsistent_functions_are_errors() {
        let b = Builder::new();
        let x = b.input(1, 4).id();
        let g = b.into_graph();
        let f = function("f", vec![arg("a", 1)], "f64", Output::Scalar(x));
        assert!(matches!(
            try_emit_function(&g, &f),
            Err(EmitError::UnknownArgument {
                arg: 1,
                count: 1,
                ..
            })
        ));
        let f = function(
            "f",
            vec![arg("a", 1), arg("b", 4)],
            "f64",
            Output::Scalar(x),
        );
        let err = try_emit_function(&g, &f).unwrap_err();
        assert!(
            matches!(
                err,
                EmitError::IndexOutOfRange {
                    index: 4,
                    len: 4,
                    ..
                }
            ),
            "{err}"
        );
        assert_eq!(
            err.to_string(),
            "function `f`: input node n0 reads `b[4]`, but `b` has length 4"
        );
        let f = function(
            "f",
            vec![arg("t3", 1), arg("b", 5)],
            "f64",
            Output::Scalar(x),
        );
        assert!(matches!(
            try_emit_function(&g, &f),
            Err(EmitError::ReservedName { .. })
        ));
        let f = function(
            "f",
            vec![arg("b", 1), arg("b", 5)],
            "f64",
            Output::Scalar(x),
        );
        assert!(matches!(
            try_emit_function(&g, &f),
            Err(EmitError::ReservedName { .. })
        ));
        let f = function(
            "fn",
            vec![arg("a", 1), arg("b", 5)],
            "f64",
            Output::Scalar(x),
        );
        assert!(matches!(
            try_emit_function(&g, &f),
            Err(EmitError::InvalidName { .. })
        ));
        let f = function(
            "f",
            vec![arg("a", 1), arg("b", 5)],
            "[f64;",
            Output::Scalar(x),
        );
        assert!(matches!(
            try_emit_function(&g, &f),
            Err(EmitError::InvalidType { .. })
        ));
        // An id of a larger graph does not exist in `g`.
        let mut big = Graph::new();
        let outside = (0..8).map(|i| big.input(0, i)).last().unwrap();
        let f = function(
            "f",
            vec![arg("a", 1), arg("b", 5)],
            "f64",
            Output::Scalar(outside),
        );
        assert!(matches!(
            try_emit_function(&g, &f),
            Err(EmitError::UnknownNode { .. })
        ));
    }

    /// Compiles the emitted code with `rustc -D warnings` into a program that prints the
    /// results, runs it and compares with the interpreter bit for bit.
    #[test]
    fn emitted_code_compiles_without_warnings_and_agrees_with_eval() {
        let (g, f) = sample();
        let text = emit_text(&g, &f, MathBackend::Std);
        let program = format!(
            "{text}\n\
             pub struct Polar {{ pub r: f64, pub angle: f64, pub v: [f64; 3] }}\n\
             fn main() {{\n\
                 let p = polar(&[-0.75, 2.5], &[1.25]);\n\
                 for x in [p.r, p.angle, p.v[0], p.v[1], p.v[2]] {{\n\
                     println!(\"{{}}\", x.to_bits());\n\
                 }}\n\
             }}\n"
        );
        let dir =
            std::env::temp_dir().join(format!("agile-wrist-expr-emit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let source = dir.join("main.rs");
        let binary = dir.join("emitted");
        std::fs::write(&source, &program).unwrap();
        let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_owned());
        let status = std::process::Command::new(&rustc)
            .args([
                "--edition",
                "2021",
                "-D",
                "warnings",
                "--crate-name",
                "emitted",
                "-o",
            ])
            .arg(&binary)
            .arg(&source)
            .output()
            .unwrap_or_else(|e| panic!("cannot run {rustc}: {e}"));
        assert!(
            status.status.success(),
            "emitted code does not compile cleanly:\n{}\n{program}",
            String::from_utf8_lossy(&status.stderr)
        );
        let run = std::process::Command::new(&binary).output().unwrap();
        let printed: Vec<u64> = String::from_utf8(run.stdout)
            .unwrap()
            .lines()
            .map(|l| l.parse().unwrap())
            .collect();
        let values = g.eval(&[&[-0.75, 2.5], &[1.25]]);
        let expected: Vec<u64> = f
            .output
            .roots()
            .iter()
            .map(|id| values[id.index()].to_bits())
            .collect();
        assert_eq!(printed, expected);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
