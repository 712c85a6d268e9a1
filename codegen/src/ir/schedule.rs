//! The schedule of a function: everything a printer needs, computed and validated once.
//!
//! A body is the live part of the graph (the nodes reachable from the outputs) in arena order,
//! one temporary `t0, t1, ...` per operation, numbered consecutively. Inputs and constants are
//! not temporaries: they are operands written inline, constants already in the precision of
//! the code. Every temporary is used (dead-code elimination is exact), and the schedule says
//! which arguments no live node reads, so that printers can mark them unused.

use crate::expr::graph::{Graph, Node, NodeId};

use super::{Function, IrError, OpCounts, Output, Precision, Real};

/// An operand of a step or a leaf of the result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Operand {
    /// The temporary `t{0}` of an earlier step.
    Temp(usize),
    /// Element `index` of argument number `arg` (checked against the argument's length).
    Input {
        /// Position of the argument in [`Function::args`].
        arg: usize,
        /// Element read.
        index: u16,
    },
    /// A constant, finite in the precision of the code.
    Const(Real),
}

/// An arithmetic operation, written infix (`a + b`) or prefix (`-a`) where the language has it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Operation {
    /// `a + b`.
    Add,
    /// `a - b`.
    Sub,
    /// `a * b`.
    Mul,
    /// `a / b`.
    Div,
    /// `-a`.
    Neg,
}

/// A call of an auxiliary function ([`super::Auxiliaries`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    /// `sqrt(a)`.
    Sqrt,
    /// `atan2(y, x)`.
    Atan2,
}

/// What one step computes.
#[derive(Clone, Debug, PartialEq)]
pub enum Instruction {
    /// An operation on one (negation) or two operands.
    Operation(Operation, Vec<Operand>),
    /// A call with one (`sqrt`) or two (`atan2`: `y`, `x`) operands.
    Call(Call, Vec<Operand>),
}

/// One step of the body: `let t{temp} = instruction;`.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// The temporary it defines; steps are numbered `0, 1, ...` in order.
    pub temp: usize,
    /// The node of the graph it computes.
    pub node: NodeId,
    /// What it computes.
    pub instruction: Instruction,
}

/// The result of a function with its leaves as operands: the shape of [`Output`].
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// One number.
    Scalar(Operand),
    /// An array of numbers.
    Array(Vec<Operand>),
    /// An array of sub-values.
    List(Vec<Value>),
    /// A tuple of sub-values.
    Tuple(Vec<Value>),
    /// A struct.
    Struct {
        /// The struct type, as in [`Output::Struct`].
        type_name: String,
        /// Field names and values, in order.
        fields: Vec<(String, Value)>,
    },
}

impl Value {
    /// Every leaf, in order of appearance (with repetitions).
    pub fn leaves(&self) -> Vec<Operand> {
        let mut leaves = Vec::new();
        self.collect(&mut leaves);
        leaves
    }

    fn collect(&self, leaves: &mut Vec<Operand>) {
        match self {
            Value::Scalar(o) => leaves.push(*o),
            Value::Array(os) => leaves.extend_from_slice(os),
            Value::List(items) | Value::Tuple(items) => {
                for item in items {
                    item.collect(leaves);
                }
            }
            Value::Struct { fields, .. } => {
                for (_, item) in fields {
                    item.collect(leaves);
                }
            }
        }
    }
}

/// A [`Function`] validated against its graph in one precision, with its body in order.
#[derive(Clone, Debug)]
pub struct Schedule<'f> {
    function: &'f Function,
    precision: Precision,
    steps: Vec<Step>,
    output: Value,
    args_used: Vec<bool>,
    counts: OpCounts,
}

impl<'f> Schedule<'f> {
    /// The schedule of `function` over `graph` in `precision`, or why it cannot be printed:
    /// names that are not identifiers or are reserved (`tN`, `sqrt`, `atan2`, an argument twice),
    /// a return type or struct type that does not parse, an output node outside the graph, an
    /// input past the arguments or their lengths, a constant that is not finite in `precision`.
    pub fn new(
        graph: &Graph,
        function: &'f Function,
        precision: Precision,
    ) -> Result<Self, IrError> {
        check_names(function)?;
        let roots = function.output.roots();
        if let Some(&node) = roots.iter().find(|id| id.index() >= graph.len()) {
            return Err(IrError::UnknownNode {
                function: function.name.clone(),
                node,
            });
        }
        let live = graph.live_nodes(roots.iter().copied());

        let mut operands: Vec<Option<Operand>> = vec![None; graph.len()];
        let mut args_used = vec![false; function.args.len()];
        let mut counts = OpCounts::default();
        let mut steps = Vec::new();
        for id in graph.ids().filter(|id| live[id.index()]) {
            let node = graph.node(id);
            counts.record(&node);
            // Operands precede their users in the arena, so theirs are known.
            let o = |id: NodeId| operands[id.index()].expect("operands precede their users");
            let instruction = match node {
                Node::Const(c) => {
                    let real =
                        precision
                            .constant(graph, id, c)
                            .ok_or_else(|| IrError::NotFinite {
                                function: function.name.clone(),
                                node: id,
                                value: c,
                                precision,
                            })?;
                    operands[id.index()] = Some(Operand::Const(real));
                    continue;
                }
                Node::Input { arg, index } => {
                    let a = function.args.get(usize::from(arg)).ok_or_else(|| {
                        IrError::UnknownArgument {
                            function: function.name.clone(),
                            node: id,
                            arg,
                            count: function.args.len(),
                        }
                    })?;
                    if usize::from(index) >= a.len {
                        return Err(IrError::IndexOutOfRange {
                            function: function.name.clone(),
                            node: id,
                            name: a.name.clone(),
                            index,
                            len: a.len,
                        });
                    }
                    args_used[usize::from(arg)] = true;
                    operands[id.index()] = Some(Operand::Input {
                        arg: usize::from(arg),
                        index,
                    });
                    continue;
                }
                Node::Add(a, b) => Instruction::Operation(Operation::Add, vec![o(a), o(b)]),
                Node::Sub(a, b) => Instruction::Operation(Operation::Sub, vec![o(a), o(b)]),
                Node::Mul(a, b) => Instruction::Operation(Operation::Mul, vec![o(a), o(b)]),
                Node::Div(a, b) => Instruction::Operation(Operation::Div, vec![o(a), o(b)]),
                Node::Neg(a) => Instruction::Operation(Operation::Neg, vec![o(a)]),
                Node::Sqrt(a) => Instruction::Call(Call::Sqrt, vec![o(a)]),
                Node::Atan2(y, x) => Instruction::Call(Call::Atan2, vec![o(y), o(x)]),
            };
            let temp = steps.len();
            operands[id.index()] = Some(Operand::Temp(temp));
            steps.push(Step {
                temp,
                node: id,
                instruction,
            });
        }
        let output = value(&function.output, &operands);
        Ok(Self {
            function,
            precision,
            steps,
            output,
            args_used,
            counts,
        })
    }

    /// The function scheduled.
    pub fn function(&self) -> &'f Function {
        self.function
    }

    /// The precision of every number.
    pub fn precision(&self) -> Precision {
        self.precision
    }

    /// The body: one step per live operation, in arena order.
    pub fn steps(&self) -> &[Step] {
        &self.steps
    }

    /// The result, over the operands of the body.
    pub fn output(&self) -> &Value {
        &self.output
    }

    /// For every argument, whether a live node reads it.
    pub fn args_used(&self) -> &[bool] {
        &self.args_used
    }

    /// The operation counts of the body (those of every printer).
    pub fn counts(&self) -> OpCounts {
        self.counts
    }
}

/// The output with every node replaced by its operand (all live, so all known).
fn value(output: &Output, operands: &[Option<Operand>]) -> Value {
    let o = |id: &NodeId| operands[id.index()].expect("output nodes are live");
    match output {
        Output::Scalar(id) => Value::Scalar(o(id)),
        Output::Array(ids) => Value::Array(ids.iter().map(o).collect()),
        Output::List(items) => Value::List(items.iter().map(|i| value(i, operands)).collect()),
        Output::Tuple(items) => Value::Tuple(items.iter().map(|i| value(i, operands)).collect()),
        Output::Struct { type_name, fields } => Value::Struct {
            type_name: type_name.clone(),
            fields: fields
                .iter()
                .map(|(name, item)| (name.clone(), value(item, operands)))
                .collect(),
        },
    }
}

/// The function name, argument names, return type, struct types and field names.
fn check_names(f: &Function) -> Result<(), IrError> {
    ident(&f.name, "function name", f)?;
    for (i, a) in f.args.iter().enumerate() {
        let is_temp = a.name.len() > 1
            && a.name.starts_with('t')
            && a.name[1..].bytes().all(|b| b.is_ascii_digit());
        let reserved = is_temp || a.name == "sqrt" || a.name == "atan2";
        if reserved || f.args[..i].iter().any(|o| o.name == a.name) {
            return Err(IrError::ReservedName {
                function: f.name.clone(),
                name: a.name.clone(),
            });
        }
        ident(&a.name, "argument name", f)?;
    }
    syn::parse_str::<syn::Type>(&f.return_type).map_err(|e| IrError::InvalidType {
        function: f.name.clone(),
        text: f.return_type.clone(),
        message: e.to_string(),
    })?;
    check_output(&f.output, f)
}

fn check_output(output: &Output, f: &Function) -> Result<(), IrError> {
    match output {
        Output::Scalar(_) | Output::Array(_) => Ok(()),
        Output::List(items) | Output::Tuple(items) => {
            items.iter().try_for_each(|item| check_output(item, f))
        }
        Output::Struct { type_name, fields } => {
            syn::parse_str::<syn::Path>(type_name).map_err(|e| IrError::InvalidType {
                function: f.name.clone(),
                text: type_name.clone(),
                message: e.to_string(),
            })?;
            for (name, item) in fields {
                ident(name, "field name", f)?;
                check_output(item, f)?;
            }
            Ok(())
        }
    }
}

/// An identifier of every printed language (a Rust identifier, not a keyword).
fn ident(name: &str, what: &'static str, f: &Function) -> Result<(), IrError> {
    syn::parse_str::<syn::Ident>(name)
        .map(|_| ())
        .map_err(|_| IrError::InvalidName {
            function: f.name.clone(),
            what,
            name: name.to_owned(),
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::graph::TypeConstant;
    use crate::expr::rules::RULES;
    use crate::ir::Arg;

    fn function(output: Output) -> Function {
        Function {
            name: "f".into(),
            doc: "f".into(),
            args: vec![Arg {
                name: "a".into(),
                len: 2,
                doc: "a".into(),
            }],
            return_type: "[f64; 2]".into(),
            output,
        }
    }

    #[test]
    fn steps_are_the_live_operations_in_arena_order_with_consecutive_temporaries() {
        let mut g = Graph::new(RULES);
        let x = g.input(0, 0);
        let y = g.input(0, 1);
        let dead = g.div(x, y);
        let s = g.add(x, y);
        let half = g.constant(0.5);
        let p = g.mul(half, s);
        let r = g.sqrt(p);
        let f = function(Output::Array(vec![r, x]));
        let schedule = Schedule::new(&g, &f, Precision::F64).expect("valid");
        let nodes: Vec<NodeId> = schedule.steps().iter().map(|s| s.node).collect();
        assert_eq!(nodes, vec![s, p, r], "dead {dead} left out, order kept");
        let temps: Vec<usize> = schedule.steps().iter().map(|s| s.temp).collect();
        assert_eq!(temps, vec![0, 1, 2]);
        assert_eq!(
            schedule.steps()[1].instruction,
            Instruction::Operation(
                Operation::Mul,
                vec![Operand::Const(Real::F64(0.5)), Operand::Temp(0)]
            )
        );
        assert_eq!(
            schedule.output(),
            &Value::Array(vec![Operand::Temp(2), Operand::Input { arg: 0, index: 0 }])
        );
        assert_eq!(schedule.args_used(), &[true]);
        let counts = schedule.counts();
        assert_eq!(
            (counts.add_sub, counts.mul, counts.sqrt, counts.div),
            (1, 1, 1, 0)
        );
    }

    #[test]
    fn the_saturation_constant_is_the_largest_power_of_two_of_each_type() {
        let mut g = Graph::new(RULES);
        let x = g.input(0, 0);
        let sat = g.type_constant(TypeConstant::Saturation);
        let y = g.mul(sat, x);
        let f = function(Output::Array(vec![y, y]));
        let constant = |precision| {
            let schedule = Schedule::new(&g, &f, precision).expect("valid");
            match &schedule.steps()[0].instruction {
                Instruction::Operation(Operation::Mul, operands) => operands[0],
                other => panic!("{other:?}"),
            }
        };
        assert_eq!(
            constant(Precision::F64),
            Operand::Const(Real::F64(2f64.powi(1023)))
        );
        assert_eq!(
            constant(Precision::F32),
            Operand::Const(Real::F32(2f32.powi(127)))
        );
    }

    #[test]
    fn a_constant_beyond_f32_is_an_error_not_a_silent_power_of_two() {
        // 2^1023 that the model did not name: before the IR, every f32 backend wrote 2^127.
        for value in [2f64.powi(1023), 1e60] {
            let mut g = Graph::new(RULES);
            let x = g.input(0, 0);
            let c = g.constant(value);
            let y = g.mul(c, x);
            let f = function(Output::Array(vec![y, x]));
            assert!(Schedule::new(&g, &f, Precision::F64).is_ok());
            let err = Schedule::new(&g, &f, Precision::F32).expect_err("not finite in f32");
            assert!(
                matches!(err, IrError::NotFinite { node, precision: Precision::F32, .. } if node == c),
                "{err}"
            );
            assert!(err.to_string().contains("is not finite in F32"), "{err}");
        }
    }

    #[test]
    fn dead_inputs_are_not_read_and_their_arguments_are_unused() {
        let mut g = Graph::new(RULES);
        let x = g.input(0, 1);
        let _dead = g.input(1, 0);
        let f = Function {
            args: vec![
                Arg {
                    name: "a".into(),
                    len: 2,
                    doc: "a".into(),
                },
                Arg {
                    name: "b".into(),
                    len: 1,
                    doc: "b".into(),
                },
            ],
            ..function(Output::Scalar(x))
        };
        let schedule = Schedule::new(&g, &f, Precision::F64).expect("valid");
        assert_eq!(schedule.args_used(), &[true, false]);
        assert!(schedule.steps().is_empty());
    }
}
