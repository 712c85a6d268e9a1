//! Emission of straight-line C99 functions from a [`Graph`]: the same live nodes in the same
//! arena order as the Rust backend ([`super::emit`]), one `const <real> tN = a op b;` per
//! operation, so that a C compiler that does not contract or reassociate (ISO C modes of gcc
//! and clang, `-ffp-contract=off`) computes exactly what the Rust code computes.
//!
//! A function `name(args) -> Type` becomes `void <prefix>name(const <real> a[N], ...,
//! <prefix>Type *out)`; the result is written field by field through `out`. Constants are
//! written in shortest round-trip form (`0.5`, `-2.0`, `1e-7`), for `f32` rounded once from the
//! `f64` value and suffixed `f` (`0.70710677f`), negative ones parenthesised as operands.
//! `sqrt` is `<math.h>`'s `sqrt`/`sqrtf`; `atan2` is `<prefix>atan2` (the branch-free function
//! of [`super::atan2`]) or `<math.h>`'s `atan2`/`atan2f`.

use std::fmt::Write as _;

use super::atan2::Atan2;
use super::emit::{Function, OpCounts, Output, Precision};
use super::graph::{Graph, Node, NodeId};

/// Why a [`Function`] cannot be emitted as C. Generated code is ours, so each is a generator
/// bug.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum CEmitError {
    /// The function does not return a struct (the C backend writes results through `out`).
    #[error("function `{function}`: the C backend needs a struct result, found {found}")]
    NotAStruct {
        /// The function being emitted.
        function: String,
        /// What it returns instead.
        found: &'static str,
    },
    /// A tuple inside the result, which C has no literal for.
    #[error("function `{function}`: field `{field}` is a tuple, which the C backend cannot write")]
    Tuple {
        /// The function being emitted.
        function: String,
        /// The field.
        field: String,
    },
    /// An output or operand refers to a node that is not in the graph, or an input that the
    /// function does not have.
    #[error("function `{function}`: {what}")]
    Inconsistent {
        /// The function being emitted.
        function: String,
        /// What is wrong.
        what: String,
    },
}

/// The C spelling of a precision: `double` or `float`.
pub fn c_type(precision: Precision) -> &'static str {
    match precision {
        Precision::F64 => "double",
        Precision::F32 => "float",
    }
}

/// A constant as a C literal, without parentheses: `0.5`, `-2.0`, `1e-7`; for `f32` rounded
/// once from `value` and suffixed: `0.5f`.
///
/// # Panics
/// If `value` is not finite (in `f32` for [`Precision::F32`]).
pub fn c_constant(value: f64, precision: Precision) -> String {
    match precision {
        Precision::F64 => {
            assert!(
                value.is_finite(),
                "c_constant: non-finite constant {value:?}"
            );
            format!("{:?}", value + 0.0)
        }
        Precision::F32 => {
            let single = super::emit::f32_constant(value);
            assert!(
                single.is_finite(),
                "c_constant: constant {value:?} is not finite in f32"
            );
            format!("{:?}f", single + 0.0)
        }
    }
}

/// One emitted C function.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CFunction {
    /// The prototype without the final `;`, e.g.
    /// `void aw_kinematics(const aw_real r[9], const aw_real w[3], const aw_real e[3], aw_Kinematics *out)`.
    pub prototype: String,
    /// The definition (prototype and body).
    pub definition: String,
    /// Operation counts of the body (those of the Rust backend for the same function).
    pub ops: OpCounts,
}

/// Emits `f` as a C function named `<prefix><name>`, numbers of type `real` (a typedef of
/// `double` or `float` matching `precision`), the result struct `<prefix><ReturnType>`;
/// angles through `atan2` (with [`Atan2::BranchFree`], the caller emits `<prefix>atan2`).
pub fn emit_c_function(
    graph: &Graph,
    f: &Function,
    precision: Precision,
    atan2: Atan2,
    prefix: &str,
    real: &str,
) -> Result<CFunction, CEmitError> {
    let inconsistent = |what: String| CEmitError::Inconsistent {
        function: f.name.clone(),
        what,
    };
    let fields = match &f.output {
        Output::Struct { fields, .. } => fields,
        Output::Scalar(_) => return Err(not_a_struct(f, "a scalar")),
        Output::Array(_) | Output::List(_) => return Err(not_a_struct(f, "an array")),
        Output::Tuple(_) => return Err(not_a_struct(f, "a tuple")),
    };
    let roots = f.output.roots();
    if let Some(node) = roots.iter().find(|id| id.index() >= graph.len()) {
        return Err(inconsistent(format!(
            "output node {node} is not in the graph"
        )));
    }
    let live = graph.live_nodes(roots.iter().copied());
    let (sqrt, platform_atan2) = match precision {
        Precision::F64 => ("sqrt", "atan2"),
        Precision::F32 => ("sqrtf", "atan2f"),
    };
    let atan2 = match atan2 {
        Atan2::BranchFree => format!("{prefix}atan2"),
        Atan2::Platform => platform_atan2.to_owned(),
    };

    let mut temps: Vec<Option<usize>> = vec![None; graph.len()];
    let mut arg_used = vec![false; f.args.len()];
    let mut counts = OpCounts::default();
    let mut body = String::new();
    let mut next = 0usize;
    for id in graph.ids().filter(|id| live[id.index()]) {
        let node = graph.node(id);
        counts.record(&node);
        let atom = |id: NodeId, operand: bool| -> String {
            atom(graph, f, &temps, id, operand, precision)
        };
        let expr = match node {
            Node::Const(_) => continue,
            Node::Input { arg, index } => {
                let a = f
                    .args
                    .get(usize::from(arg))
                    .ok_or_else(|| inconsistent(format!("input node {id} reads argument {arg}")))?;
                if usize::from(index) >= a.len {
                    return Err(inconsistent(format!(
                        "input node {id} reads {}[{index}] of length {}",
                        a.name, a.len
                    )));
                }
                arg_used[usize::from(arg)] = true;
                continue;
            }
            Node::Add(a, b) => format!("{} + {}", atom(a, true), atom(b, true)),
            Node::Sub(a, b) => format!("{} - {}", atom(a, true), atom(b, true)),
            Node::Mul(a, b) => format!("{} * {}", atom(a, true), atom(b, true)),
            Node::Div(a, b) => format!("{} / {}", atom(a, true), atom(b, true)),
            Node::Neg(a) => format!("-{}", atom(a, true)),
            Node::Sqrt(a) => format!("{sqrt}({})", atom(a, false)),
            Node::Atan2(y, x) => format!("{atan2}({}, {})", atom(y, false), atom(x, false)),
        };
        let _ = writeln!(body, "    const {real} t{next} = {expr};");
        temps[id.index()] = Some(next);
        next += 1;
    }
    for (field, output) in fields {
        store(
            graph,
            f,
            &temps,
            precision,
            &format!("out->{field}"),
            field,
            output,
            &mut body,
        )?;
    }

    let mut params: Vec<String> = f
        .args
        .iter()
        .map(|a| format!("const {real} {}[{}]", a.name, a.len))
        .collect();
    params.push(format!("{prefix}{} *out", f.return_type));
    let prototype = format!("void {prefix}{}({})", f.name, params.join(", "));
    let unused: String = f
        .args
        .iter()
        .zip(&arg_used)
        .filter(|(_, &used)| !used)
        .map(|(a, _)| format!("    (void){};\n", a.name))
        .collect();
    let definition = format!("{prototype}\n{{\n{unused}{body}}}\n");
    Ok(CFunction {
        prototype,
        definition,
        ops: counts,
    })
}

fn not_a_struct(f: &Function, found: &'static str) -> CEmitError {
    CEmitError::NotAStruct {
        function: f.name.clone(),
        found,
    }
}

/// A node as a C operand: its temporary, `name[index]` or a constant literal.
fn atom(
    graph: &Graph,
    f: &Function,
    temps: &[Option<usize>],
    id: NodeId,
    operand: bool,
    precision: Precision,
) -> String {
    if let Some(t) = temps[id.index()] {
        return format!("t{t}");
    }
    match graph.node(id) {
        Node::Input { arg, index } => format!("{}[{index}]", f.args[usize::from(arg)].name),
        Node::Const(c) => {
            let text = c_constant(c.value(), precision);
            if operand && text.starts_with('-') {
                format!("({text})")
            } else {
                text
            }
        }
        // Operations are emitted in arena order, so their temporaries exist already.
        other => unreachable!("emit_c: operation {other:?} used before its definition"),
    }
}

/// Writes the assignments of `output` to the lvalue `place`.
#[allow(clippy::too_many_arguments)]
fn store(
    graph: &Graph,
    f: &Function,
    temps: &[Option<usize>],
    precision: Precision,
    place: &str,
    field: &str,
    output: &Output,
    body: &mut String,
) -> Result<(), CEmitError> {
    let value = |id: NodeId| atom(graph, f, temps, id, false, precision);
    match output {
        Output::Scalar(id) => {
            let _ = writeln!(body, "    {place} = {};", value(*id));
        }
        Output::Array(ids) => {
            for (i, &id) in ids.iter().enumerate() {
                let _ = writeln!(body, "    {place}[{i}] = {};", value(id));
            }
        }
        Output::List(items) => {
            for (i, item) in items.iter().enumerate() {
                store(
                    graph,
                    f,
                    temps,
                    precision,
                    &format!("{place}[{i}]"),
                    field,
                    item,
                    body,
                )?;
            }
        }
        Output::Struct { fields, .. } => {
            for (name, item) in fields {
                store(
                    graph,
                    f,
                    temps,
                    precision,
                    &format!("{place}.{name}"),
                    name,
                    item,
                    body,
                )?;
            }
        }
        Output::Tuple(_) => {
            return Err(CEmitError::Tuple {
                function: f.name.clone(),
                field: field.to_owned(),
            })
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::emit::Arg;
    use crate::expr::sym::Builder;

    fn sample() -> (Graph, Function) {
        let b = Builder::new();
        let [y, x] = b.inputs::<2>(0);
        let [_k] = b.inputs::<1>(1);
        let r = (x.square() + y.square()).sqrt();
        let angle = y.atan2(x);
        let scaled = (x - y) * -0.5;
        let output = Output::Struct {
            type_name: "Polar".to_owned(),
            fields: vec![
                ("r".to_owned(), r.to_output()),
                (
                    "inner".to_owned(),
                    Output::Struct {
                        type_name: "Inner".to_owned(),
                        fields: vec![(
                            "v".to_owned(),
                            Output::Array(vec![angle.id(), scaled.id()]),
                        )],
                    },
                ),
            ],
        };
        let args = vec![
            Arg {
                name: "q".into(),
                len: 2,
                doc: "q".into(),
            },
            Arg {
                name: "k".into(),
                len: 1,
                doc: "k".into(),
            },
        ];
        let f = Function {
            name: "polar".into(),
            doc: "Test.".into(),
            args,
            return_type: "Polar".into(),
            output,
        };
        (b.into_graph(), f)
    }

    #[test]
    fn c_function_writes_every_field_through_out_and_voids_unused_arguments() {
        let (g, f) = sample();
        let c = emit_c_function(&g, &f, Precision::F64, Atan2::Platform, "aw_", "aw_real").unwrap();
        println!("{}", c.definition);
        assert_eq!(
            c.prototype,
            "void aw_polar(const aw_real q[2], const aw_real k[1], aw_Polar *out)"
        );
        assert!(c.definition.contains("    (void)k;\n"), "{}", c.definition);
        assert!(c.definition.contains("sqrt(t2)"), "{}", c.definition);
        assert!(
            c.definition.contains("atan2(q[0], q[1])"),
            "{}",
            c.definition
        );
        assert!(c.definition.contains("(-0.5)"), "{}", c.definition);
        assert!(
            c.definition.contains("    out->r = t3;\n"),
            "{}",
            c.definition
        );
        assert!(
            c.definition.contains("    out->inner.v[0] = t4;\n"),
            "{}",
            c.definition
        );
        assert_eq!(c.ops.sqrt, 1);
    }

    #[test]
    fn f32_functions_use_float_math_and_suffixed_constants() {
        let (g, f) = sample();
        let c = emit_c_function(&g, &f, Precision::F32, Atan2::Platform, "x_", "x_real").unwrap();
        assert!(c.definition.contains("sqrtf(t2)"), "{}", c.definition);
        assert!(
            c.definition.contains("atan2f(q[0], q[1])"),
            "{}",
            c.definition
        );
        assert!(c.definition.contains("(-0.5f)"), "{}", c.definition);
        assert!(!c.definition.contains("double"), "{}", c.definition);
    }

    #[test]
    fn constants_round_trip_and_round_once_to_f32() {
        for v in [0.5, 0.1, 1e-7, 1e21, 123.456, 0.9659258262890683, -2.0] {
            let text = c_constant(v, Precision::F64);
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{text}"
            );
            let single = c_constant(v, Precision::F32);
            let digits = single.strip_suffix('f').unwrap();
            assert_eq!(digits.parse::<f32>().unwrap(), v as f32, "{single}");
        }
        assert_eq!(c_constant(-0.0, Precision::F64), "0.0");
        assert_eq!(c_constant(1e-60, Precision::F32), "0.0f");
    }

    #[test]
    fn a_function_without_a_struct_result_is_refused() {
        let (g, mut f) = sample();
        f.output = Output::Scalar(f.output.roots()[0]);
        assert!(matches!(
            emit_c_function(&g, &f, Precision::F64, Atan2::Platform, "aw_", "aw_real"),
            Err(CEmitError::NotAStruct { .. })
        ));
    }
}
