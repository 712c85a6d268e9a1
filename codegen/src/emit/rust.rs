//! The Rust printer: straight-line functions from a [`Schedule`], with `proc-macro2` +
//! `quote`, formatted with `syn` + `prettyplease`; and the output structs of a [`Schema`].
//!
//! A body is one `let tN = ...;` per step of the schedule. Inputs are read inline as
//! `name[index]` (a constant index into `&[f64; N]`, checked by the schedule, so it cannot
//! panic) and constants are inline literals ([`constant_tokens`]), negative ones parenthesised
//! when they are an operand (`t3 * (-0.5f64)`). `sqrt` and `atan2` are calls to the private
//! shims of [`super::shims`].
//!
//! An argument that no live node reads is named `_name`, and a scalar result is the tail
//! expression of the body rather than a `let` returned at once, so the generated code needs no
//! lint allowances.

use proc_macro2::{Group, Ident, Literal, Span, TokenStream, TokenTree};
use quote::{format_ident, quote};

use super::rust_constants::constant_tokens;
use crate::ir::{
    print, Call, FieldSchema, Operand, Operation, Position, Precision, Printer, Real, Schedule,
    Schema, Shape, Value,
};

/// `#[inline] pub fn name(args...) -> ReturnType { ... }` of `schedule`, with the doc of the
/// function, its arguments and its operation counts; numbers of the schedule's precision.
pub fn emit_function(schedule: &Schedule<'_>) -> TokenStream {
    let f = schedule.function();
    let precision = schedule.precision();
    let real = ident(precision.rust_type());
    let mut body = Body {
        args: f.args.iter().map(|a| ident(&a.name)).collect(),
        lets: Vec::new(),
        tail: TokenStream::new(),
    };
    print(schedule, &mut body);
    let statements = body.lets.iter().map(|(t, e)| quote!(let #t = #e;));
    let tail = &body.tail;

    let name = ident(&f.name);
    // Checked by the schedule: a Rust type.
    let return_type = retype(
        f.return_type
            .parse()
            .unwrap_or_else(|e| panic!("schedule of `{}`: return type does not lex: {e}", f.name)),
        precision,
    );
    let params = f.args.iter().zip(schedule.args_used()).map(|(a, &used)| {
        let n = if used {
            ident(&a.name)
        } else {
            format_ident!("_{}", a.name)
        };
        let len = Literal::usize_unsuffixed(a.len);
        quote!(#n: &[#real; #len])
    });
    let docs = doc_lines(schedule)
        .into_iter()
        .map(|line| quote!(#[doc = #line]));
    quote! {
        #(#docs)*
        #[inline]
        pub fn #name(#(#params),*) -> #return_type {
            #(#statements)*
            #tail
        }
    }
}

/// The structs of `schema` as `#[repr(C)]` Rust items with numbers of `precision`.
pub fn struct_items(schema: &Schema, precision: Precision) -> TokenStream {
    let real = ident(precision.rust_type());
    schema
        .structs
        .iter()
        .map(|s| {
            let docs = doc_attrs(s.doc);
            let name = ident(s.name);
            let fields = s.fields.iter().map(|field| {
                let docs = doc_attrs(field.doc);
                let name = ident(field.name);
                let ty = match field.shape {
                    Shape::Scalar => quote!(#real),
                    Shape::Array(n) => {
                        let n = Literal::usize_unsuffixed(n);
                        quote!([#real; #n])
                    }
                    Shape::Struct(t) => {
                        let t = ident(t);
                        quote!(#t)
                    }
                    Shape::PerBaseParameter(_) => unresolved(s.name),
                };
                quote!(#(#docs)* pub #name: #ty)
            });
            // The standard library implements `Default` for arrays of at most 32 entries
            // only: a struct with a longer one gets its `Default` written out (all zeros).
            let long_array = |f: &FieldSchema| matches!(f.shape, Shape::Array(n) if n > 32);
            if !s.fields.iter().any(long_array) {
                return quote! {
                    #(#docs)*
                    #[repr(C)]
                    #[derive(Clone, Copy, Debug, Default, PartialEq)]
                    pub struct #name {
                        #(#fields),*
                    }
                };
            }
            let zeros = s.fields.iter().map(|field| {
                let field_name = ident(field.name);
                let zero = Literal::f64_unsuffixed(0.0);
                match field.shape {
                    Shape::Scalar => quote!(#field_name: #zero),
                    Shape::Array(n) => {
                        let n = Literal::usize_unsuffixed(n);
                        quote!(#field_name: [#zero; #n])
                    }
                    Shape::Struct(t) => {
                        let t = ident(t);
                        quote!(#field_name: #t::default())
                    }
                    Shape::PerBaseParameter(_) => unresolved(s.name),
                }
            });
            quote! {
                #(#docs)*
                #[repr(C)]
                #[derive(Clone, Copy, Debug, PartialEq)]
                pub struct #name {
                    #(#fields),*
                }
                impl Default for #name {
                    fn default() -> Self {
                        Self { #(#zeros),* }
                    }
                }
            }
        })
        .collect()
}

/// A schema that [`Schema::resolved`] did not resolve reached a printer: a generator bug.
pub(crate) fn unresolved(name: &str) -> ! {
    panic!("output schema: struct `{name}` has a length per base parameter that was not resolved")
}

/// `#[doc = " line"]` for every line of a schema doc.
fn doc_attrs(doc: &str) -> Vec<TokenStream> {
    doc.lines()
        .map(|line| {
            let line = format!(" {line}");
            quote!(#[doc = #line])
        })
        .collect()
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

/// `tokens` with every `f64` identifier replaced by the type of `precision` (inside groups too;
/// literals and doc strings are left alone): a return type written with `f64`, for `f32` code.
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

/// An identifier the schedule has checked (or one of this printer's own).
pub(super) fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

/// The doc comment lines (each emitted as `#[doc = line]`, i.e. `///line`).
fn doc_lines(schedule: &Schedule<'_>) -> Vec<String> {
    let f = schedule.function();
    let counts = schedule.counts();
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

/// The body being printed: its `let`s and its tail expression.
struct Body {
    /// Argument names, by position.
    args: Vec<Ident>,
    lets: Vec<(Ident, TokenStream)>,
    tail: TokenStream,
}

impl Body {
    fn push(&mut self, temp: usize, expr: TokenStream) {
        self.lets.push((format_ident!("t{}", temp), expr));
    }

    /// A value as a literal of the return type.
    fn literal(&self, value: &Value) -> TokenStream {
        value_tokens(value, &|o| self.operand(o, Position::Alone))
    }
}

/// The Rust literal of a scheduled value (arrays, tuples, structs), each number spelt by
/// `leaf`: the one walk of the scalar and the lanes printers, which differ only in how an
/// operand is written.
pub(super) fn value_tokens(value: &Value, leaf: &dyn Fn(&Operand) -> TokenStream) -> TokenStream {
    match value {
        Value::Scalar(o) => leaf(o),
        Value::Array(os) => {
            let items = os.iter().map(leaf);
            quote!([#(#items),*])
        }
        Value::List(items) => {
            let items = items.iter().map(|v| value_tokens(v, leaf));
            quote!([#(#items),*])
        }
        Value::Tuple(items) => {
            let items = items.iter().map(|v| value_tokens(v, leaf));
            quote!((#(#items,)*))
        }
        Value::Struct { type_name, fields } => {
            // Checked by the schedule: a Rust path.
            let path: TokenStream = type_name.parse().unwrap_or_else(|e| {
                panic!("schedule: struct type `{type_name}` does not lex: {e}")
            });
            let fields = fields.iter().map(|(name, v)| {
                let name = ident(name);
                let value = value_tokens(v, leaf);
                quote!(#name: #value)
            });
            quote!(#path { #(#fields),* })
        }
    }
}

impl Printer for Body {
    type Code = TokenStream;

    fn constant(&self, value: Real, position: Position) -> TokenStream {
        let tokens = constant_tokens(value);
        if position == Position::Operand && value.is_negative() {
            quote!((#tokens))
        } else {
            tokens
        }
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
        let expr = match (operation, operands.as_slice()) {
            (Operation::Add, [a, b]) => quote!(#a + #b),
            (Operation::Sub, [a, b]) => quote!(#a - #b),
            (Operation::Mul, [a, b]) => quote!(#a * #b),
            (Operation::Div, [a, b]) => quote!(#a / #b),
            (Operation::Neg, [a]) => quote!(-#a),
            (op, operands) => panic!("schedule: {op:?} with {} operands", operands.len()),
        };
        self.push(temp, expr);
    }

    fn call(&mut self, temp: usize, call: Call, operands: Vec<TokenStream>) {
        let expr = match call {
            Call::Sqrt => quote!(sqrt(#(#operands),*)),
            Call::Atan2 => quote!(atan2(#(#operands),*)),
        };
        self.push(temp, expr);
    }

    fn store(&mut self, value: &Value) {
        // A scalar result computed by the last step is the tail expression itself
        // (`let t9 = ...; t9` would trip `clippy::let_and_return`); a scalar result that is a
        // temporary is the last step, since every other live node is one of its operands.
        if let Value::Scalar(crate::ir::Operand::Temp(_)) = value {
            if let Some((_, expr)) = self.lets.pop() {
                self.tail = expr;
                return;
            }
        }
        self.tail = self.literal(value);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::emit::shims::shims;
    use crate::expr::graph::Graph;
    use crate::expr::rules::RULES;
    use crate::expr::sym::{Builder, Vec3};
    use crate::ir::{
        count_live, count_ops, Arg, Atan2, Auxiliaries, Function, IrError, MathBackend, OpCounts,
        Output,
    };

    /// The one seam: schedule, then print.
    fn emit(graph: &Graph, f: &Function) -> Result<(TokenStream, OpCounts), IrError> {
        let schedule = Schedule::new(graph, f, Precision::F64)?;
        Ok((emit_function(&schedule), schedule.counts()))
    }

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
                ("r".to_owned(), Output::from(r)),
                ("angle".to_owned(), Output::from(angle)),
                ("v".to_owned(), Output::from(v)),
            ],
        };
        let f = function("polar", vec![arg("q", 2), arg("k", 1)], "Polar", output);
        (b.into_graph(), f)
    }

    fn emit_text(graph: &Graph, f: &Function, backend: MathBackend) -> String {
        let (tokens, counts) = emit(graph, f).unwrap();
        let mut file = shims(
            backend,
            &Auxiliaries::of(&counts, Atan2::Platform),
            Precision::F64,
        );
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
    fn emitted_function_parses_and_reads_like_hand_written_code() {
        // (That generation is deterministic is the freshness test's: it compares, in a process
        // of its own, with the checked-in bytes.)
        let (g, f) = sample();
        let text = emit_text(&g, &f, MathBackend::Std);
        syn::parse_file(&text).unwrap();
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
        let (tokens, counts) = emit(&g, &f).unwrap();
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
        let (x, c) = (Output::from(x), Output::from(b.constant(2.0)));
        let g = b.into_graph();
        let f = function("pick", vec![arg("a", 2), arg("z", 3)], "f64", x);
        let text = emit_text(&g, &f, MathBackend::Std);
        assert!(
            text.contains("pub fn pick(a: &[f64; 2], _z: &[f64; 3]) -> f64 {\n    a[0]\n}"),
            "{text}"
        );
        let f = function("two", vec![arg("a", 2)], "f64", c);
        let (tokens, counts) = emit(&g, &f).unwrap();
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
        let e = Output::from((x + y) * x);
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
            Output::Tuple(vec![Output::from(m), Output::from(x)]),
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
            emit(&g, &f),
            Err(IrError::UnknownArgument {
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
        let err = emit(&g, &f).unwrap_err();
        assert!(
            matches!(
                err,
                IrError::IndexOutOfRange {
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
        assert!(matches!(emit(&g, &f), Err(IrError::ReservedName { .. })));
        let f = function(
            "f",
            vec![arg("b", 1), arg("b", 5)],
            "f64",
            Output::Scalar(x),
        );
        assert!(matches!(emit(&g, &f), Err(IrError::ReservedName { .. })));
        let f = function(
            "fn",
            vec![arg("a", 1), arg("b", 5)],
            "f64",
            Output::Scalar(x),
        );
        assert!(matches!(emit(&g, &f), Err(IrError::InvalidName { .. })));
        let f = function(
            "f",
            vec![arg("a", 1), arg("b", 5)],
            "[f64;",
            Output::Scalar(x),
        );
        assert!(matches!(emit(&g, &f), Err(IrError::InvalidType { .. })));
        // An id of a larger graph does not exist in `g`.
        let mut big = Graph::new(RULES);
        let outside = (0..8).map(|i| big.input(0, i)).last().unwrap();
        let f = function(
            "f",
            vec![arg("a", 1), arg("b", 5)],
            "f64",
            Output::Scalar(outside),
        );
        assert!(matches!(emit(&g, &f), Err(IrError::UnknownNode { .. })));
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
