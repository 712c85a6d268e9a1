//! Emission of the batch forms: every [`Function`] once more, over a lane type `L: Lanes`
//! instead of one number, walking the same live nodes in the same arena order as
//! [`super::emit`], so that each lane computes exactly what the scalar function computes.
//!
//! For a function `name(args) -> Type` the batch code is
//!
//! - `name_lanes<L: Lanes>(a: &[L; N], ..., out: &mut [Type])`: the body, one
//!   `let tN = a op b;` per operation as in the scalar code, constants as `L::splat(c)`,
//!   `sqrt` as `L::sqrt` (correctly rounded per lane, like the scalar `sqrt`) and `atan2` as
//!   `lanes_atan2`, which calls the scalar `atan2` shim on every lane: the lanes and the scalar
//!   code share the very same functions, so the results are the same bits. Lane `i` is written
//!   to `out[i]` for `i < min(L::LANES, out.len())`.
//! - `name_batch<L: Lanes>(a: &[[real; N]], ..., out: &mut [Type])`: `out[k]` for the state
//!   `k` of every argument, `k < n`, `n` the shortest length, in chunks of `L::LANES` states;
//!   the last chunk is padded by repeating its last state and only its valid outputs are
//!   written, so the tail runs through the same code as every other chunk.
//! - a unit struct `NameBatch` implementing `Batch`, for code generic over entry points (the
//!   runtime's dispatch to the widest lane type of the machine).
//!
//! The `Lanes` and `Batch` traits, the `f64`/`f32` implementation of `Lanes` (one lane) and
//! `lanes_atan2` are emitted once per file by [`batch_support`].

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

use super::emit::{constant_tokens_in, Function, Output, Precision};
use super::graph::{Graph, Node, NodeId};

/// The `Lanes` and `Batch` traits, `impl Lanes for f64` (or `f32`) and `lanes_atan2`, for
/// the batch functions of one generated module (see the module documentation).
pub fn batch_support(precision: Precision) -> TokenStream {
    let real = Ident::new(precision.rust_type(), Span::call_site());
    quote! {
        /// A vector of numbers evaluated in lock step by the batch forms (`*_lanes`, `*_batch`).
        ///
        /// The arithmetic operators and [`Lanes::sqrt`] must be the IEEE 754 operations on each
        /// lane (no fused multiply-add, no reassociation): then every lane of a batch function
        /// gives the same bits as the scalar function. `atan2` is not part of the trait: the batch
        /// code calls the scalar `atan2` of this module on every lane.
        pub trait Lanes:
            Copy
            + ::core::ops::Add<Output = Self>
            + ::core::ops::Sub<Output = Self>
            + ::core::ops::Mul<Output = Self>
            + ::core::ops::Div<Output = Self>
            + ::core::ops::Neg<Output = Self>
        {
            /// The number of lanes.
            const LANES: usize;
            /// Every lane `x`.
            fn splat(x: #real) -> Self;
            /// Lane `i` is `f(i)`, for `i` in `0..LANES`.
            fn from_fn(f: impl FnMut(usize) -> #real) -> Self;
            /// Lane `i` (`i < LANES`).
            fn lane(self, i: usize) -> #real;
            /// The correctly rounded square root of every lane.
            fn sqrt(self) -> Self;
        }

        /// One lane: the batch forms over a plain number, the same code as the scalar functions.
        impl Lanes for #real {
            const LANES: usize = 1;
            #[inline(always)]
            fn splat(x: #real) -> Self {
                x
            }
            #[inline(always)]
            fn from_fn(mut f: impl FnMut(usize) -> #real) -> Self {
                f(0)
            }
            #[inline(always)]
            fn lane(self, _i: usize) -> #real {
                self
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                sqrt(self)
            }
        }

        /// An entry point with a batch form, for code generic over the entry points (choosing the
        /// lane type at run time, splitting a batch across threads).
        pub trait Batch {
            /// The input slices, one per argument, in the order of the scalar function.
            type States<'a>: Copy + Send + Sync;
            /// The result of one state.
            type Output: Copy + Default + Send;
            /// The argument names, in order.
            const ARGS: &'static [&'static str];
            /// The length of the slice of argument `arg` (0 for `arg >= ARGS.len()`).
            fn len(states: &Self::States<'_>, arg: usize) -> usize;
            /// The states `start..end` of every argument (clamped to each slice's length).
            fn slice<'a>(states: &Self::States<'a>, start: usize, end: usize) -> Self::States<'a>;
            /// `out[k]` for state `k` of every argument, for `k` below the shortest length,
            /// in chunks of `L::LANES` states (the `*_batch` function).
            fn evaluate<L: Lanes>(states: Self::States<'_>, out: &mut [Self::Output]);
        }

        /// `s[start..end]` clamped to `s` (empty when `start >= s.len()`): `Batch::slice`.
        #[inline]
        fn clamp<T>(s: &[T], start: usize, end: usize) -> &[T] {
            let end = end.min(s.len());
            s.get(start.min(end)..end).unwrap_or(&[])
        }

        /// `atan2` of every lane through this module's scalar `atan2`: the same bits as the scalar code.
        #[inline(always)]
        fn lanes_atan2<L: Lanes>(y: L, x: L) -> L {
            L::from_fn(|i| atan2(y.lane(i), x.lane(i)))
        }
    }
}

/// The batch forms of `f` in `precision` (see the module documentation): the `*_lanes` body,
/// the `*_batch` loop and the `Batch` implementation. `f` must be emittable by
/// [`super::emit::emit_function_in`] (checked there; here an inconsistency panics).
///
/// # Panics
/// If `f`'s output is not a struct or refers to nodes or arguments it does not have (the
/// scalar emission reports those as errors first).
pub fn emit_batch_function(graph: &Graph, f: &Function, precision: Precision) -> TokenStream {
    let real = Ident::new(precision.rust_type(), Span::call_site());
    let lanes_name = format_ident!("{}_lanes", f.name);
    let batch_name = format_ident!("{}_batch", f.name);
    let unit_name = format_ident!("{}Batch", camel_case(&f.name));
    let return_type: syn::Type = syn::parse_str(&f.return_type)
        .unwrap_or_else(|e| panic!("emit_batch: return type of {}: {e}", f.name));
    let return_type = super::emit::retype(quote!(#return_type), precision);
    let arg_names: Vec<Ident> = f.args.iter().map(|a| format_ident!("{}", a.name)).collect();
    let arg_lens: Vec<Literal> = f
        .args
        .iter()
        .map(|a| Literal::usize_unsuffixed(a.len))
        .collect();

    let roots = f.output.roots();
    let live = graph.live_nodes(roots.iter().copied());
    let mut arg_used = vec![false; f.args.len()];
    let mut temps: Vec<Option<Ident>> = vec![None; graph.len()];
    let mut statements = Vec::new();
    let mut count = 0usize;
    for id in graph.ids().filter(|id| live[id.index()]) {
        match graph.node(id) {
            Node::Const(_) => {}
            Node::Input { arg, .. } => arg_used[usize::from(arg)] = true,
            node => {
                let atom = |id: NodeId| atom(graph, &temps, &arg_names, id, precision);
                let expr = match node {
                    Node::Add(a, b) => {
                        let (a, b) = (atom(a), atom(b));
                        quote!(#a + #b)
                    }
                    Node::Sub(a, b) => {
                        let (a, b) = (atom(a), atom(b));
                        quote!(#a - #b)
                    }
                    Node::Mul(a, b) => {
                        let (a, b) = (atom(a), atom(b));
                        quote!(#a * #b)
                    }
                    Node::Div(a, b) => {
                        let (a, b) = (atom(a), atom(b));
                        quote!(#a / #b)
                    }
                    Node::Neg(a) => {
                        let a = atom(a);
                        quote!(-#a)
                    }
                    Node::Sqrt(a) => {
                        let a = atom(a);
                        quote!(L::sqrt(#a))
                    }
                    Node::Atan2(y, x) => {
                        let (y, x) = (atom(y), atom(x));
                        quote!(lanes_atan2(#y, #x))
                    }
                    Node::Const(_) | Node::Input { .. } => unreachable!("handled above"),
                };
                let temp = format_ident!("t{count}");
                count += 1;
                statements.push(quote!(let #temp = #expr;));
                temps[id.index()] = Some(temp);
            }
        }
    }
    let value = output_lane(graph, &temps, &arg_names, &f.output, precision);

    let lane_params = f
        .args
        .iter()
        .zip(&arg_names)
        .zip(&arg_used)
        .zip(&arg_lens)
        .map(|(((_, n), &used), len)| {
            let n = if used {
                n.clone()
            } else {
                format_ident!("_{}", n)
            };
            quote!(#n: &[L; #len])
        });
    let batch_params = arg_names
        .iter()
        .zip(&arg_lens)
        .map(|(n, len)| quote!(#n: &[[#real; #len]]));
    let gathers = arg_names.iter().zip(&arg_lens).map(|(n, len)| {
        quote! {
            let #n: [L; #len] = ::core::array::from_fn(|j| L::from_fn(|i| #n[(start + i).min(last)][j]));
        }
    });
    let arg_names_str: Vec<String> = f.args.iter().map(|a| a.name.clone()).collect();
    let indices: Vec<Literal> = (0..f.args.len()).map(Literal::usize_unsuffixed).collect();
    let state_types = arg_lens.iter().map(|len| quote!(&'a [[#real; #len]]));
    let lane_doc = format!(
        " The batch body of [`{}`]: the same operations in the same order on every lane of `L`; \
         lane `i` is written to `out[i]` for `i < min(L::LANES, out.len())`.",
        f.name
    );
    let batch_doc = format!(
        " [`{}`] of every state: `out[k]` from state `k` of every argument, for `k` below the \
         shortest length, in chunks of `L::LANES` states through [`{}_lanes`] (the last chunk \
         padded by repeating its last state; only valid outputs are written).",
        f.name, f.name
    );
    let unit_doc = format!(
        " The entry point [`{}`], for code generic over entry points ([`Batch`]).",
        f.name
    );
    let first = &arg_names[0];
    let rest = &arg_names[1..];
    quote! {
        #[doc = #lane_doc]
        #[inline(always)]
        pub fn #lanes_name<L: Lanes>(#(#lane_params,)* out: &mut [#return_type]) {
            #(#statements)*
            for (i, o) in out.iter_mut().enumerate().take(L::LANES) {
                *o = #value;
            }
        }

        #[doc = #batch_doc]
        #[inline(always)]
        pub fn #batch_name<L: Lanes>(#(#batch_params,)* out: &mut [#return_type]) {
            let n = out.len().min(#first.len())#(.min(#rest.len()))*;
            let mut start = 0;
            while start < n {
                let end = if n - start < L::LANES { n } else { start + L::LANES };
                let last = end - 1;
                #(#gathers)*
                #lanes_name(#(&#arg_names,)* &mut out[start..end]);
                start = end;
            }
        }

        #[doc = #unit_doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct #unit_name;

        impl Batch for #unit_name {
            type States<'a> = (#(#state_types,)*);
            type Output = #return_type;
            const ARGS: &'static [&'static str] = &[#(#arg_names_str),*];
            #[inline]
            fn len(states: &Self::States<'_>, arg: usize) -> usize {
                match arg {
                    #(#indices => states.#indices.len(),)*
                    _ => 0,
                }
            }
            #[inline]
            fn slice<'a>(states: &Self::States<'a>, start: usize, end: usize) -> Self::States<'a> {
                (#(clamp(states.#indices, start, end),)*)
            }
            #[inline(always)]
            fn evaluate<L: Lanes>(states: Self::States<'_>, out: &mut [Self::Output]) {
                #batch_name::<L>(#(states.#indices,)* out);
            }
        }
    }
}

/// `inverse_dynamics_complete` -> `InverseDynamicsComplete`.
fn camel_case(name: &str) -> String {
    name.split('_')
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map(|first| first.to_ascii_uppercase().to_string() + c.as_str())
                .unwrap_or_default()
        })
        .collect()
}

/// A node as an operand in the lane code: its temporary, `name[index]` or `L::splat(c)`.
fn atom(
    graph: &Graph,
    temps: &[Option<Ident>],
    arg_names: &[Ident],
    id: NodeId,
    precision: Precision,
) -> TokenStream {
    if let Some(t) = &temps[id.index()] {
        return quote!(#t);
    }
    match graph.node(id) {
        Node::Input { arg, index } => {
            let name = &arg_names[usize::from(arg)];
            let index = Literal::usize_unsuffixed(usize::from(index));
            quote!(#name[#index])
        }
        Node::Const(c) => {
            let c = constant_tokens_in(c.value(), precision);
            quote!(L::splat(#c))
        }
        other => unreachable!("emit_batch: operation {other:?} used before its definition"),
    }
}

/// The value of lane `i` of `output` (a literal of the scalar output type).
fn output_lane(
    graph: &Graph,
    temps: &[Option<Ident>],
    arg_names: &[Ident],
    output: &Output,
    precision: Precision,
) -> TokenStream {
    let lane = |id: NodeId| {
        if let (None, Some(c)) = (&temps[id.index()], graph.const_value(id)) {
            return constant_tokens_in(c, precision);
        }
        let a = atom(graph, temps, arg_names, id, precision);
        quote!(#a.lane(i))
    };
    match output {
        Output::Scalar(id) => lane(*id),
        Output::Array(ids) => {
            let items = ids.iter().map(|&id| lane(id));
            quote!([#(#items),*])
        }
        Output::List(items) => {
            let items = items
                .iter()
                .map(|o| output_lane(graph, temps, arg_names, o, precision));
            quote!([#(#items),*])
        }
        Output::Tuple(items) => {
            let items = items
                .iter()
                .map(|o| output_lane(graph, temps, arg_names, o, precision));
            quote!((#(#items,)*))
        }
        Output::Struct { type_name, fields } => {
            let path: syn::Path = syn::parse_str(type_name)
                .unwrap_or_else(|e| panic!("emit_batch: struct type {type_name}: {e}"));
            let fields = fields.iter().map(|(name, o)| {
                let name = format_ident!("{}", name);
                let value = output_lane(graph, temps, arg_names, o, precision);
                quote!(#name: #value)
            });
            quote!(#path { #(#fields),* })
        }
    }
}
