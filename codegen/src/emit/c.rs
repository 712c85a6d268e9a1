//! The C99 printer: straight-line functions from a [`Schedule`], the same steps in the same
//! order as the Rust printer, one `const <real> tN = a op b;` per step, so that a C compiler
//! that does not contract or reassociate (ISO C modes of gcc and clang, `-ffp-contract=off`)
//! computes exactly what the Rust code computes.
//!
//! A function `name(args) -> Type` becomes `void <prefix>name(const <real> a[N], ...,
//! <prefix>Type *out)`; the result is written field by field through `out`. Constants are
//! written in shortest round-trip form (`0.5`, `-2.0`, `1e-7`), `f32` ones suffixed `f`
//! (`0.70710677f`), negative ones parenthesised as operands. `sqrt` is `<math.h>`'s
//! `sqrt`/`sqrtf`; `atan2` is `<prefix>atan2` (the branch-free function of [`super::atan2`]) or
//! `<math.h>`'s `atan2`/`atan2f`.

use std::fmt::Write as _;

use crate::ir::{
    print, Atan2, Call, IrError, OpCounts, Operation, Output, Position, Precision, Printer, Real,
    Schedule, Value,
};

/// The C spelling of a precision: `double` or `float`.
pub fn c_type(precision: Precision) -> &'static str {
    match precision {
        Precision::F64 => "double",
        Precision::F32 => "float",
    }
}

/// A constant as a C literal, without parentheses: `0.5`, `-2.0`, `1e-7`; an `f32` suffixed:
/// `0.5f`.
///
/// # Panics
/// If `value` is not finite (a [`Schedule`] holds only finite constants).
pub fn c_constant(value: Real) -> String {
    match value {
        Real::F64(v) => {
            assert!(v.is_finite(), "c_constant: non-finite constant {v:?}");
            format!("{:?}", v + 0.0)
        }
        Real::F32(v) => {
            assert!(v.is_finite(), "c_constant: non-finite constant {v:?}");
            format!("{:?}f", v + 0.0)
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
    /// Operation counts of the body (those of the Rust printer for the same function).
    pub ops: OpCounts,
}

/// `schedule` as a C function named `<prefix><name>`, numbers of type `real` (a typedef of
/// `double` or `float` matching the schedule's precision), the result struct
/// `<prefix><ReturnType>`; angles through `atan2` (with [`Atan2::BranchFree`], the caller
/// emits `<prefix>atan2`). An error if the result is not a struct or holds a tuple, which C
/// cannot write.
pub fn emit_c_function(
    schedule: &Schedule<'_>,
    atan2: Atan2,
    prefix: &str,
    real: &str,
) -> Result<CFunction, IrError> {
    let f = schedule.function();
    check_struct(&f.output, &f.name)?;
    let (sqrt, platform_atan2) = match schedule.precision() {
        Precision::F64 => ("sqrt", "atan2"),
        Precision::F32 => ("sqrtf", "atan2f"),
    };
    let mut body = Body {
        args: f.args.iter().map(|a| a.name.clone()).collect(),
        real,
        sqrt,
        atan2: match atan2 {
            Atan2::BranchFree => format!("{prefix}atan2"),
            Atan2::Platform => platform_atan2.to_owned(),
        },
        text: String::new(),
    };
    print(schedule, &mut body);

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
        .zip(schedule.args_used())
        .filter(|(_, &used)| !used)
        .map(|(a, _)| format!("    (void){};\n", a.name))
        .collect();
    let definition = format!("{prototype}\n{{\n{unused}{}}}\n", body.text);
    Ok(CFunction {
        prototype,
        definition,
        ops: schedule.counts(),
    })
}

/// A struct result with no tuple inside: what the C printer can write through `out`.
fn check_struct(output: &Output, function: &str) -> Result<(), IrError> {
    let found = match output {
        Output::Struct { fields, .. } => {
            return match fields
                .iter()
                .find_map(|(name, item)| tuple_field(item, name))
            {
                Some(field) => Err(IrError::Tuple {
                    function: function.to_owned(),
                    field,
                }),
                None => Ok(()),
            };
        }
        Output::Scalar(_) => "a scalar",
        Output::Array(_) | Output::List(_) => "an array",
        Output::Tuple(_) => "a tuple",
    };
    Err(IrError::NotAStruct {
        function: function.to_owned(),
        found,
    })
}

/// The field (`field` or one nested in it) that holds a tuple, if any.
fn tuple_field(output: &Output, field: &str) -> Option<String> {
    match output {
        Output::Scalar(_) | Output::Array(_) => None,
        Output::Tuple(_) => Some(field.to_owned()),
        Output::List(items) => items.iter().find_map(|item| tuple_field(item, field)),
        Output::Struct { fields, .. } => fields
            .iter()
            .find_map(|(name, item)| tuple_field(item, name)),
    }
}

/// The body being printed.
struct Body<'a> {
    /// Argument names, by position.
    args: Vec<String>,
    real: &'a str,
    sqrt: &'static str,
    atan2: String,
    text: String,
}

impl Body<'_> {
    fn define(&mut self, temp: usize, expr: &str) {
        let _ = writeln!(self.text, "    const {} t{temp} = {expr};", self.real);
    }

    /// Writes the assignments of `value` to the lvalue `place`.
    fn store_at(&mut self, place: &str, value: &Value) {
        match value {
            Value::Scalar(o) => {
                let v = self.operand(o, Position::Alone);
                let _ = writeln!(self.text, "    {place} = {v};");
            }
            Value::Array(os) => {
                for (i, o) in os.iter().enumerate() {
                    let v = self.operand(o, Position::Alone);
                    let _ = writeln!(self.text, "    {place}[{i}] = {v};");
                }
            }
            Value::List(items) => {
                for (i, item) in items.iter().enumerate() {
                    self.store_at(&format!("{place}[{i}]"), item);
                }
            }
            Value::Struct { fields, .. } => {
                for (name, item) in fields {
                    self.store_at(&format!("{place}.{name}"), item);
                }
            }
            // Refused by `check_struct` before printing.
            Value::Tuple(_) => {}
        }
    }
}

impl Printer for Body<'_> {
    type Code = String;

    fn constant(&self, value: Real, position: Position) -> String {
        let text = c_constant(value);
        if position == Position::Operand && text.starts_with('-') {
            format!("({text})")
        } else {
            text
        }
    }

    fn input(&self, arg: usize, index: u16) -> String {
        format!("{}[{index}]", self.args[arg])
    }

    fn temp(&self, temp: usize) -> String {
        format!("t{temp}")
    }

    fn operation(&mut self, temp: usize, operation: Operation, operands: Vec<String>) {
        let expr = match (operation, operands.as_slice()) {
            (Operation::Add, [a, b]) => format!("{a} + {b}"),
            (Operation::Sub, [a, b]) => format!("{a} - {b}"),
            (Operation::Mul, [a, b]) => format!("{a} * {b}"),
            (Operation::Div, [a, b]) => format!("{a} / {b}"),
            (Operation::Neg, [a]) => format!("-{a}"),
            (op, operands) => panic!("schedule: {op:?} with {} operands", operands.len()),
        };
        self.define(temp, &expr);
    }

    fn call(&mut self, temp: usize, call: Call, operands: Vec<String>) {
        let name = match call {
            Call::Sqrt => self.sqrt.to_owned(),
            Call::Atan2 => self.atan2.clone(),
        };
        let expr = format!("{name}({})", operands.join(", "));
        self.define(temp, &expr);
    }

    fn store(&mut self, value: &Value) {
        // Anything but a struct is refused by `check_struct` before printing.
        if let Value::Struct { fields, .. } = value {
            for (field, item) in fields {
                self.store_at(&format!("out->{field}"), item);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::graph::Graph;
    use crate::expr::sym::Builder;
    use crate::ir::{Arg, Function};

    fn emit(
        g: &Graph,
        f: &Function,
        precision: Precision,
        prefix: &str,
        real: &str,
    ) -> Result<CFunction, IrError> {
        let schedule = Schedule::new(g, f, precision)?;
        emit_c_function(&schedule, Atan2::Platform, prefix, real)
    }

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
                ("r".to_owned(), Output::from(r)),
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
        let c = emit(&g, &f, Precision::F64, "aw_", "aw_real").unwrap();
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
        let c = emit(&g, &f, Precision::F32, "x_", "x_real").unwrap();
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
            let text = c_constant(Real::F64(v));
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{text}"
            );
            let single = c_constant(Real::F32(v as f32));
            let digits = single.strip_suffix('f').unwrap();
            assert_eq!(digits.parse::<f32>().unwrap(), v as f32, "{single}");
        }
        assert_eq!(c_constant(Real::F64(-0.0)), "0.0");
        let tiny = |v: f64| Precision::F32.round(v).expect("finite in f32");
        assert_eq!(c_constant(tiny(1e-60)), "0.0f");
        assert_eq!(c_constant(tiny(-1e-60)), "0.0f");
        assert_eq!(Precision::F32.round(1e60), None, "overflows f32");
    }

    #[test]
    fn a_tuple_inside_the_result_is_refused_naming_its_field() {
        let (g, mut f) = sample();
        let x = f.output.roots()[0];
        f.output = Output::Struct {
            type_name: "Polar".to_owned(),
            fields: vec![(
                "pair".to_owned(),
                Output::List(vec![Output::Tuple(vec![Output::Scalar(x)])]),
            )],
        };
        let err = emit(&g, &f, Precision::F64, "aw_", "aw_real").expect_err("a tuple");
        assert_eq!(
            err,
            IrError::Tuple {
                function: "polar".to_owned(),
                field: "pair".to_owned()
            }
        );
    }

    #[test]
    fn a_function_without_a_struct_result_is_refused() {
        let (g, mut f) = sample();
        f.output = Output::Scalar(f.output.roots()[0]);
        assert!(matches!(
            emit(&g, &f, Precision::F64, "aw_", "aw_real"),
            Err(IrError::NotAStruct { .. })
        ));
    }
}
