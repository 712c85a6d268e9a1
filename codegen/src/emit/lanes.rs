//! The lanes printer: the batch forms of every function once more over several states at once
//! (lanes), printing the same [`Schedule`] as the scalar printer ([`super::rust`]), so that
//! every lane computes exactly what the scalar function computes.
//!
//! Each generated module gets three batch modules, one per [`Flavor`], with the same bodies
//! over a different lane type:
//!
//! - `batch`: portable safe Rust over arrays (`[f64; 4]`, `[f32; 8]`), every operation a tiny
//!   `#[inline(always)]` function applying the scalar operation lane by lane
//!   (`lanes_mul(a, b) = [a[0] * b[0], ...]`, `sqrt` and `atan2` through the scalar shims);
//! - `batch_sse2` (x86-64): 128-bit vectors (`__m128d`, `__m128`: 2 or 4 lanes);
//! - `batch_avx` (x86-64): 256-bit vectors (`__m256d`, `__m256`: 4 or 8 lanes).
//!
//! The vector flavors call `core::arch` intrinsics, which are safe functions inside
//! `#[target_feature]` functions (Rust 1.87): the generated crate stays free of `unsafe`, and
//! their public functions carry `#[target_feature(enable = "sse2")]` or `"avx"`, so a caller
//! without those features calls them in `unsafe` after checking the CPU (the runtime does).
//! Nothing is generic: type checking and linting cost what the scalar code costs.
//!
//! Bit-identity: IEEE 754 `+ - * /` and `sqrt` are correctly rounded per lane, negation flips
//! the sign bit as the scalar `-x` does, nothing is fused into a multiply-add, and `atan2` is
//! the scalar `atan2` on every lane. So every lane gives the scalar function's bits.
//!
//! For a function `name(args) -> Type` each batch module has
//!
//! - `name_lanes(a: &[Lanes; N], ..., out: &mut [Type])` (private): the body, one `let tN =
//!   lanes_op(a, b);` per operation of the scalar code, constants as `lanes_splat(c)`; lane `i`
//!   is written to `out[i]` for `i < min(LANES, out.len())`;
//! - `name_batch(a: &[[real; N]], ..., out: &mut [Type])`: `out[k]` from state `k` of every
//!   argument, for `k` below the shortest length, in chunks of `LANES` states; the last chunk
//!   is padded by repeating its last state and only its valid outputs are written, so the tail
//!   runs through the same code as every other chunk.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

use super::rust::{ident, retype, value_tokens};
use super::rust_constants::constant_tokens;
use crate::ir::{
    print, Auxiliaries, Call, Operand, Operation, Position, Precision, Printer, Real, Schedule,
    Value,
};

/// The lane type of one batch module.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flavor {
    /// Arrays of numbers, portable safe Rust (`batch`).
    Portable,
    /// x86-64 SSE2 vectors, 128 bits (`batch_sse2`).
    Sse2,
    /// x86-64 AVX vectors, 256 bits (`batch_avx`).
    Avx,
}

impl Flavor {
    /// Every flavor, in the order the modules are emitted.
    pub const ALL: [Flavor; 3] = [Flavor::Portable, Flavor::Sse2, Flavor::Avx];

    /// The module name.
    pub fn module(self) -> &'static str {
        match self {
            Flavor::Portable => "batch",
            Flavor::Sse2 => "batch_sse2",
            Flavor::Avx => "batch_avx",
        }
    }

    /// The number of lanes in `precision`.
    pub fn lanes(self, precision: Precision) -> usize {
        let f64_lanes = match self {
            Flavor::Portable | Flavor::Avx => 4,
            Flavor::Sse2 => 2,
        };
        match precision {
            Precision::F64 => f64_lanes,
            Precision::F32 => 2 * f64_lanes,
        }
    }

    /// The target feature of the vector flavors.
    fn feature(self) -> Option<&'static str> {
        match self {
            Flavor::Portable => None,
            Flavor::Sse2 => Some("sse2"),
            Flavor::Avx => Some("avx"),
        }
    }

    /// The attributes of the small helpers and of the `*_lanes` bodies: `#[inline(always)]`,
    /// or `#[inline]` with the target feature (the two do not combine).
    fn inline_attrs(self) -> TokenStream {
        match self.feature() {
            None => quote!(#[inline(always)]),
            Some(feature) => quote!(#[inline] #[target_feature(enable = #feature)]),
        }
    }

    /// The attributes of the public `*_batch` functions: the portable ones are `#[inline]`
    /// (compiled only where used: x86-64 callers use the vector flavors), the vector ones are
    /// compiled once, in the generated crate.
    fn batch_attrs(self) -> TokenStream {
        match self.feature() {
            None => quote!(#[inline]),
            Some(feature) => quote!(#[target_feature(enable = #feature)]),
        }
    }
}

/// The batch modules of one generated module: for every [`Flavor`], the lane type, its
/// operations and the batch forms of `schedules` (see the module documentation), all in
/// `precision`. `auxiliaries` are those of the whole file: the shims the lane operations call
/// exist exactly when the scalar code uses them.
pub fn batch_modules(
    schedules: &[Schedule<'_>],
    precision: Precision,
    auxiliaries: &Auxiliaries,
) -> TokenStream {
    Flavor::ALL
        .iter()
        .map(|&flavor| {
            let name = format_ident!("{}", flavor.module());
            let support = batch_support(flavor, precision, auxiliaries);
            let forms = schedules.iter().map(|s| emit_batch_function(s, flavor));
            let n = flavor.lanes(precision);
            let real = precision.rust_type();
            let doc = match flavor {
                Flavor::Portable => format!(
                    " Batch forms over {n} `{real}` lanes in arrays: portable safe Rust (see the \
                     crate documentation)."
                ),
                Flavor::Sse2 => format!(
                    " Batch forms over {n} `{real}` lanes in SSE2 vectors (x86-64, 128 bits); \
                     the functions need the `sse2` target feature, which every x86-64 CPU has."
                ),
                Flavor::Avx => format!(
                    " Batch forms over {n} `{real}` lanes in AVX vectors (x86-64, 256 bits); \
                     the functions need the `avx` target feature: call them only on a CPU that \
                     has it."
                ),
            };
            let cfg = match flavor {
                Flavor::Portable => quote!(),
                Flavor::Sse2 | Flavor::Avx => quote!(#[cfg(target_arch = "x86_64")]),
            };
            let arch = match flavor {
                Flavor::Portable => quote!(),
                Flavor::Sse2 | Flavor::Avx => quote!(
                    use ::core::arch::x86_64 as arch;
                ),
            };
            quote! {
                #[doc = #doc]
                #cfg
                pub mod #name {
                    #arch
                    use super::*;

                    #support
                    #(#forms)*
                }
            }
        })
        .collect()
}

/// `LANES`, `Lanes`, the lane operations (`lanes_splat`, `lanes_add`, ..., `lanes_sqrt` and
/// `lanes_atan2` when the module calls them), `lanes_array`, `lanes_from_array` and
/// `lanes_gather` of `flavor` in `precision`.
fn batch_support(flavor: Flavor, precision: Precision, auxiliaries: &Auxiliaries) -> TokenStream {
    let real = Ident::new(precision.rust_type(), Span::call_site());
    let n = flavor.lanes(precision);
    let count = Literal::usize_unsuffixed(n);
    let idx: Vec<Literal> = (0..n).map(Literal::usize_unsuffixed).collect();
    let attrs = flavor.inline_attrs();
    // Lane `i` of a chunk reads state `min(start + i, last)` (`start <= last`).
    let rows = (0..n).map(|i| {
        if i == 0 {
            quote!(&states[start])
        } else {
            let i = Literal::usize_unsuffixed(i);
            quote!(&states[(start + #i).min(last)])
        }
    });
    // `_mm_add_pd`, `_mm256_mul_ps`, ...
    let (prefix, suffix) = match (flavor, precision) {
        (Flavor::Sse2, Precision::F64) => ("_mm", "pd"),
        (Flavor::Sse2, Precision::F32) => ("_mm", "ps"),
        (_, Precision::F64) => ("_mm256", "pd"),
        (_, Precision::F32) => ("_mm256", "ps"),
    };
    let intrinsic = |op: &str| format_ident!("{prefix}_{op}_{suffix}");
    let lanes_type = match (flavor, precision) {
        (Flavor::Portable, _) => quote!([#real; LANES]),
        (Flavor::Sse2, Precision::F64) => quote!(arch::__m128d),
        (Flavor::Sse2, Precision::F32) => quote!(arch::__m128),
        (Flavor::Avx, Precision::F64) => quote!(arch::__m256d),
        (Flavor::Avx, Precision::F32) => quote!(arch::__m256),
    };
    let binary = |name: &str, op: TokenStream, op_name: &str| {
        let name = format_ident!("{}", name);
        let doc = format!(" `a {op} b` on every lane.");
        let body = match flavor {
            Flavor::Portable => quote!([#(a[#idx] #op b[#idx]),*]),
            _ => {
                let f = intrinsic(op_name);
                quote!(arch::#f(a, b))
            }
        };
        quote! {
            #[doc = #doc]
            #attrs
            fn #name(a: Lanes, b: Lanes) -> Lanes {
                #body
            }
        }
    };
    let add = binary("lanes_add", quote!(+), "add");
    let sub = binary("lanes_sub", quote!(-), "sub");
    let mul = binary("lanes_mul", quote!(*), "mul");
    let div = binary("lanes_div", quote!(/), "div");
    let (splat, neg, sqrt_body, from_array, array) = match flavor {
        Flavor::Portable => (
            quote!([x; LANES]),
            quote!([#(-a[#idx]),*]),
            quote!([#(sqrt(a[#idx])),*]),
            quote!(a),
            quote!(a),
        ),
        _ => {
            let (set1, xor, sqrt, setr) = (
                intrinsic("set1"),
                intrinsic("xor"),
                intrinsic("sqrt"),
                intrinsic("setr"),
            );
            (
                quote!(arch::#set1(x)),
                quote!(arch::#xor(a, arch::#set1(-0.0))),
                quote!(arch::#sqrt(a)),
                quote!(arch::#setr(#(a[#idx]),*)),
                simd_array(flavor, precision),
            )
        }
    };
    let sqrt = auxiliaries.sqrt.then(|| {
        quote! {
            /// The square root of every lane, correctly rounded (as the scalar `sqrt`).
            #attrs
            fn lanes_sqrt(a: Lanes) -> Lanes {
                #sqrt_body
            }
        }
    });
    let atan2 = auxiliaries.atan2.is_some().then(|| {
        quote! {
            /// The scalar `atan2` on every lane: the same bits as the scalar code.
            #attrs
            fn lanes_atan2(y: Lanes, x: Lanes) -> Lanes {
                let (y, x) = (lanes_array(y), lanes_array(x));
                lanes_from_array([#(atan2(y[#idx], x[#idx])),*])
            }
        }
    });
    let lanes_doc = format!(" The number of states evaluated together: {n} `{real}` lanes.");
    let neg_doc = " `-a` on every lane (flips the sign bit, as the scalar negation).";
    quote! {
        #[doc = #lanes_doc]
        pub const LANES: usize = #count;

        /// One number of every lane (lane `i` belongs to state `i` of a chunk).
        pub type Lanes = #lanes_type;

        /// `x` on every lane.
        #attrs
        fn lanes_splat(x: #real) -> Lanes {
            #splat
        }

        #add
        #sub
        #mul
        #div

        #[doc = #neg_doc]
        #attrs
        fn lanes_neg(a: Lanes) -> Lanes {
            #neg
        }

        #sqrt
        #atan2

        /// The lanes of `a`, in order.
        #attrs
        fn lanes_array(a: Lanes) -> [#real; LANES] {
            #array
        }

        /// Lane `i` is `a[i]`.
        #attrs
        fn lanes_from_array(a: [#real; LANES]) -> Lanes {
            #from_array
        }

        /// Number `j` of the states `start..=last` of `states`, as lanes: lane `i` holds state
        /// `min(start + i, last)`, so a short last chunk repeats its last state.
        #attrs
        fn lanes_gather<const N: usize>(states: &[[#real; N]], start: usize, last: usize) -> [Lanes; N] {
            let rows = [#(#rows),*];
            let mut lanes = [lanes_splat(0.0); N];
            for (j, lane) in lanes.iter_mut().enumerate() {
                *lane = lanes_from_array([#(rows[#idx][j]),*]);
            }
            lanes
        }
    }
}

/// The body of `lanes_array` of a vector flavor: every lane read by safe intrinsics (the
/// low lane by `cvtsd`/`cvtss`, the others moved down first).
fn simd_array(flavor: Flavor, precision: Precision) -> TokenStream {
    // The lanes of a 128-bit vector `v`.
    let half = |v: TokenStream| match precision {
        Precision::F64 => vec![
            quote!(arch::_mm_cvtsd_f64(#v)),
            quote!(arch::_mm_cvtsd_f64(arch::_mm_unpackhi_pd(#v, #v))),
        ],
        Precision::F32 => {
            let mut lanes = vec![quote!(arch::_mm_cvtss_f32(#v))];
            for k in 1..4i32 {
                let mask = Literal::i32_unsuffixed(0x55 * k);
                lanes.push(quote!(arch::_mm_cvtss_f32(arch::_mm_shuffle_ps::<#mask>(#v, #v))));
            }
            lanes
        }
    };
    match flavor {
        Flavor::Sse2 => {
            let lanes = half(quote!(a));
            quote!([#(#lanes),*])
        }
        _ => {
            let (lo, hi) = match precision {
                Precision::F64 => (
                    quote!(arch::_mm256_castpd256_pd128(a)),
                    quote!(arch::_mm256_extractf128_pd::<1>(a)),
                ),
                Precision::F32 => (
                    quote!(arch::_mm256_castps256_ps128(a)),
                    quote!(arch::_mm256_extractf128_ps::<1>(a)),
                ),
            };
            let lanes = half(quote!(lo)).into_iter().chain(half(quote!(hi)));
            quote! {
                let (lo, hi) = (#lo, #hi);
                [#(#lanes),*]
            }
        }
    }
}

/// The batch forms of `schedule` in `flavor` (see the module documentation): the `*_lanes`
/// body and the `*_batch` loop.
pub fn emit_batch_function(schedule: &Schedule<'_>, flavor: Flavor) -> TokenStream {
    let f = schedule.function();
    let precision = schedule.precision();
    let real = Ident::new(precision.rust_type(), Span::call_site());
    let lanes_name = format_ident!("{}_lanes", f.name);
    let batch_name = format_ident!("{}_batch", f.name);
    // Checked by the schedule: a Rust type.
    let return_type = retype(
        f.return_type
            .parse()
            .unwrap_or_else(|e| panic!("schedule of `{}`: return type does not lex: {e}", f.name)),
        precision,
    );
    let arg_names: Vec<Ident> = f.args.iter().map(|a| ident(&a.name)).collect();
    let arg_lens: Vec<Literal> = f
        .args
        .iter()
        .map(|a| Literal::usize_unsuffixed(a.len))
        .collect();

    let mut body = Lanes {
        args: arg_names.clone(),
        statements: Vec::new(),
        conversions: Vec::new(),
        value: TokenStream::new(),
    };
    print(schedule, &mut body);
    let Lanes {
        statements,
        conversions,
        value,
        ..
    } = body;

    let lane_params = arg_names
        .iter()
        .zip(schedule.args_used())
        .zip(&arg_lens)
        .map(|((n, &used), len)| {
            let n = if used {
                n.clone()
            } else {
                format_ident!("_{}", n)
            };
            quote!(#n: &[Lanes; #len])
        });
    let batch_params = arg_names
        .iter()
        .zip(&arg_lens)
        .map(|(n, len)| quote!(#n: &[[#real; #len]]));
    let gathers = arg_names
        .iter()
        .map(|n| quote!(let #n = lanes_gather(#n, start, last);));
    let lane_doc = format!(
        " The batch body of [`{}`]: its operations in the same order on every lane; lane `i` \
         is written to `out[i]` for `i < min(LANES, out.len())`.",
        f.name
    );
    let batch_doc = format!(
        " [`{}`] of every state: `out[k]` from state `k` of every argument, for `k` below the \
         shortest length, in chunks of [`LANES`] states (the last chunk padded by repeating its \
         last state; only valid outputs are written). The same bits as the scalar function, \
         state by state.",
        f.name
    );
    let safety = flavor.feature().map(|feature| {
        let line = format!(
            " The CPU must have the `{feature}` target feature: code compiled without it calls \
             this function in `unsafe`, after checking (`is_x86_feature_detected!(\"{feature}\")`)."
        );
        quote! {
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = #line]
        }
    });
    let inline_attrs = flavor.inline_attrs();
    let batch_attrs = flavor.batch_attrs();
    quote! {
        #[doc = #lane_doc]
        #inline_attrs
        fn #lanes_name(#(#lane_params,)* out: &mut [#return_type]) {
            #(#statements)*
            #(#conversions)*
            for (i, o) in out.iter_mut().enumerate().take(LANES) {
                *o = #value;
            }
        }

        #[doc = #batch_doc]
        #safety
        #batch_attrs
        pub fn #batch_name(#(#batch_params,)* out: &mut [#return_type]) {
            let n = out.len()#(.min(#arg_names.len()))*;
            let mut start = 0;
            while start < n {
                let end = n.min(start + LANES);
                let last = end - 1;
                #(#gathers)*
                #lanes_name(#(&#arg_names,)* &mut out[start..end]);
                start = end;
            }
        }
    }
}

/// The lane body being printed: one `let tN = lanes_op(..);` per step, then the conversion of
/// the temporaries the result reads to arrays of numbers, and the value of lane `i`.
struct Lanes {
    /// Argument names, by position.
    args: Vec<Ident>,
    statements: Vec<TokenStream>,
    conversions: Vec<TokenStream>,
    value: TokenStream,
}

impl Lanes {
    fn push(&mut self, temp: usize, name: &str, operands: Vec<TokenStream>) {
        let t = format_ident!("t{}", temp);
        let name = format_ident!("{}", name);
        self.statements
            .push(quote!(let #t = #name(#(#operands),*);));
    }

    /// Lane `i` of a leaf of the result: a temporary converted to an array before the output
    /// loop, an input read through `lanes_array`, a constant as the scalar literal.
    fn lane(&self, o: &Operand) -> TokenStream {
        match o {
            Operand::Const(c) => constant_tokens(*c),
            Operand::Temp(_) => {
                let a = self.operand(o, Position::Alone);
                quote!(#a[i])
            }
            Operand::Input { .. } => {
                let a = self.operand(o, Position::Alone);
                quote!(lanes_array(#a)[i])
            }
        }
    }

    /// The value of lane `i` of `value` (a literal of the scalar output type).
    fn lane_value(&self, value: &Value) -> TokenStream {
        value_tokens(value, &|o| self.lane(o))
    }
}

impl Printer for Lanes {
    type Code = TokenStream;

    fn constant(&self, value: Real, _: Position) -> TokenStream {
        let c = constant_tokens(value);
        quote!(lanes_splat(#c))
    }

    fn input(&self, arg: usize, index: u16) -> TokenStream {
        let name = &self.args[arg];
        let index = Literal::usize_unsuffixed(usize::from(index));
        quote!(#name[#index])
    }

    fn temp(&self, temp: usize) -> TokenStream {
        let t = format_ident!("t{}", temp);
        quote!(#t)
    }

    fn operation(&mut self, temp: usize, operation: Operation, operands: Vec<TokenStream>) {
        let name = match operation {
            Operation::Add => "lanes_add",
            Operation::Sub => "lanes_sub",
            Operation::Mul => "lanes_mul",
            Operation::Div => "lanes_div",
            Operation::Neg => "lanes_neg",
        };
        self.push(temp, name, operands);
    }

    fn call(&mut self, temp: usize, call: Call, operands: Vec<TokenStream>) {
        let name = match call {
            Call::Sqrt => "lanes_sqrt",
            Call::Atan2 => "lanes_atan2",
        };
        self.push(temp, name, operands);
    }

    fn store(&mut self, value: &Value) {
        // The results as arrays of numbers (each temporary once, in order of first use).
        let mut converted: Vec<usize> = Vec::new();
        for leaf in value.leaves() {
            if let Operand::Temp(t) = leaf {
                if !converted.contains(&t) {
                    converted.push(t);
                    let t = format_ident!("t{}", t);
                    self.conversions.push(quote!(let #t = lanes_array(#t);));
                }
            }
        }
        self.value = self.lane_value(value);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::emit::rust::format_file;
    use crate::expr::graph::Graph;
    use crate::expr::rules::RULES;
    use crate::ir::{Arg, Function, Output};

    #[test]
    fn batch_body_applies_the_scalar_operations_in_arena_order() {
        let mut g = Graph::new(RULES);
        let x = g.input(0, 0);
        let y = g.input(0, 1);
        let p = g.mul(x, y);
        let s = g.sqrt(p);
        let f = Function {
            name: "f".into(),
            doc: "f".into(),
            args: vec![Arg {
                name: "a".into(),
                len: 2,
                doc: "a".into(),
            }],
            return_type: "f64".into(),
            output: Output::Scalar(s),
        };
        let schedule = Schedule::new(&g, &f, Precision::F64).expect("valid function");
        let tokens = emit_batch_function(&schedule, Flavor::Portable);
        let text = format_file(tokens).expect("valid Rust");
        assert!(text.contains("let t0 = lanes_mul(a[0], a[1]);"), "{text}");
        assert!(text.contains("let t1 = lanes_sqrt(t0);"), "{text}");
        assert!(text.contains("let t1 = lanes_array(t1);"), "{text}");
        assert!(text.contains("*o = t1[i];"), "{text}");
    }

    #[test]
    fn an_invalid_function_is_an_error_of_the_schedule_not_a_panic() {
        let mut g = Graph::new(RULES);
        let x = g.input(1, 0);
        let f = Function {
            name: "f".into(),
            doc: "f".into(),
            args: vec![],
            return_type: "f64".into(),
            output: Output::Scalar(x),
        };
        assert!(matches!(
            Schedule::new(&g, &f, Precision::F64),
            Err(crate::ir::IrError::UnknownArgument { .. })
        ));
    }
}
