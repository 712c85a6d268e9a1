//! The backend-neutral intermediate representation: what every printer (Rust scalar, Rust
//! lanes, C) prints, and the one [`Schedule`] they all print from.
//!
//! - this module: [`Function`] (name, doc, [`Arg`]s, return type, [`Output`]), [`OpCounts`],
//!   [`Precision`] with its [`Real`] numbers and [`MathBackend`], [`Atan2`] and the
//!   [`Auxiliaries`] a module calls, and [`IrError`], the one error of the IR and its printers;
//! - [`schedule`]: [`Schedule`], a function validated once against its graph and precision:
//!   live operations in arena order with consecutive temporaries, the arguments used, the
//!   operation counts, the constants in the precision of the code;
//! - [`printer`]: [`Printer`], the interface a backend implements (constant, input,
//!   operation, call, store), and [`print()`], which walks a schedule through it;
//! - [`schema`]: the output structs (name, doc, fields with shapes) that every printer renders
//!   and the model fills.
//!
//! The IR reads the expression graph ([`crate::expr::graph`]); nothing here knows a target
//! language except the Rust type syntax of [`Function::return_type`], which the Rust printers
//! print and [`Schedule::new`] checks.

pub mod printer;
pub mod schedule;
pub mod schema;

use std::fmt;
use std::ops::{Add, AddAssign};

use crate::expr::graph::{ConstBits, Graph, Node, NodeId};
use crate::expr::sym::{Expr, Mat3, Vec3};

pub use printer::{print, Position, Printer};
pub use schedule::{Call, Instruction, Operand, Operation, Schedule, Step, Value};
pub use schema::{FieldSchema, Schema, Shape, StructSchema};

/// A function argument: an array of `len` numbers (`name: &[f64; len]` in Rust,
/// `const double name[len]` in C).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Arg {
    /// Parameter name (an identifier, not `tN`, `sqrt` or `atan2`).
    pub name: String,
    /// Length of the array.
    pub len: usize,
    /// One line for the function's `# Arguments` doc section (units, frame, layout).
    pub doc: String,
}

/// The value a generated function returns, built from nodes of the graph.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Output {
    /// One number.
    Scalar(NodeId),
    /// An array `[a, b, ...]` of numbers.
    Array(Vec<NodeId>),
    /// An array of sub-outputs, e.g. `[[f64; 3]; 3]` as a `List` of three `Array`s.
    List(Vec<Output>),
    /// A tuple `(a, b, ...)` of sub-outputs (Rust only).
    Tuple(Vec<Output>),
    /// A struct `TypeName { field: value, ... }`; `type_name` may be a Rust path.
    Struct {
        /// The struct type (defined by the caller of the generator, or by a [`Schema`]).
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

impl From<Expr<'_>> for Output {
    /// The expression as a scalar output.
    fn from(x: Expr<'_>) -> Self {
        Output::Scalar(x.id())
    }
}

impl From<Vec3<'_>> for Output {
    /// The vector as an array output `[x, y, z]`.
    fn from(v: Vec3<'_>) -> Self {
        Output::Array(v.ids().to_vec())
    }
}

impl From<Mat3<'_>> for Output {
    /// The matrix as a nested array output `[[m00, m01, m02], [...], [...]]` (row-major).
    fn from(m: Mat3<'_>) -> Self {
        Output::List(
            m.ids()
                .iter()
                .map(|row| Output::Array(row.to_vec()))
                .collect(),
        )
    }
}

/// A function to generate.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Function {
    /// Function name (an identifier).
    pub name: String,
    /// Doc comment, possibly several lines; the arguments and operation counts are appended.
    pub doc: String,
    /// Arguments; `Input { arg, .. }` nodes refer to them by position.
    pub args: Vec<Arg>,
    /// Return type as Rust source written with `f64`, e.g. `f64`, `[[f64; 3]; 3]` or
    /// `Kinematics` (the C printer reads a struct name).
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

/// Where the implementations of `sqrt` and `atan2` come from in generated Rust.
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
/// `f64` value (`value as f32`) except the [`TypeConstant`](crate::expr::graph::TypeConstant)s,
/// which have their own `f32` value ([`Precision::constant`]); `f32` literals and arguments,
/// and the `f32` math functions (`f32::sqrt`, `libm::sqrtf`, ...): nothing is promoted to
/// `f64`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Precision {
    /// `f64` throughout (the default).
    #[default]
    F64,
    /// `f32` throughout.
    F32,
}

/// A number of generated code, in its precision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Real {
    /// An `f64` (`double`).
    F64(f64),
    /// An `f32` (`float`).
    F32(f32),
}

impl Real {
    /// True for a number written with a minus sign (negative and not zero).
    pub fn is_negative(self) -> bool {
        match self {
            Real::F64(v) => v < 0.0,
            Real::F32(v) => v < 0.0,
        }
    }

    /// The number without its sign.
    pub fn abs(self) -> Real {
        match self {
            Real::F64(v) => Real::F64(v.abs()),
            Real::F32(v) => Real::F32(v.abs()),
        }
    }
}

impl Precision {
    /// The Rust type: `f64` or `f32`.
    pub fn rust_type(self) -> &'static str {
        match self {
            Precision::F64 => "f64",
            Precision::F32 => "f32",
        }
    }

    /// `value` rounded once to this precision (`value as f32` for `f32`); `None` if the result
    /// is not finite (an `f64` beyond `f32::MAX`).
    pub fn round(self, value: f64) -> Option<Real> {
        let real = match self {
            Precision::F64 => Real::F64(value),
            Precision::F32 => Real::F32(value as f32),
        };
        match real {
            Real::F64(v) if v.is_finite() => Some(real),
            Real::F32(v) if v.is_finite() => Some(real),
            _ => None,
        }
    }

    /// Constant node `id` of `graph` in this precision: a
    /// [`TypeConstant`](crate::expr::graph::TypeConstant) by its value in the type, any other
    /// constant rounded once from `value` ([`Precision::round`]). `None` if the result is not
    /// finite. The one rounding every backend (Rust, C, the tests' `f32` evaluators) uses.
    pub fn constant(self, graph: &Graph, id: NodeId, value: ConstBits) -> Option<Real> {
        match (graph.type_constant_of(id), self) {
            (Some(kind), Precision::F64) => Some(Real::F64(kind.f64_value())),
            (Some(kind), Precision::F32) => Some(Real::F32(kind.f32_value())),
            (None, _) => self.round(value.value()),
        }
    }
}

/// Which `atan2` generated code calls.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Atan2 {
    /// The branch-free polynomial of [`crate::emit::atan2`]: the same instruction count for
    /// every input (the default).
    #[default]
    BranchFree,
    /// The math backend's `atan2` (`f64::atan2`, `libm::atan2`, `<math.h>`): correctly
    /// rounded on glibc, but its cost depends on the argument.
    Platform,
}

/// The functions a generated module calls besides its entry points, decided once from the
/// operation counts of all its functions: each printer spells exactly these (Rust shims, lane
/// operations, the C `atan2` and its declaration).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Auxiliaries {
    /// Some function takes a square root.
    pub sqrt: bool,
    /// Some function takes an arc tangent, through this `atan2`.
    pub atan2: Option<Atan2>,
}

impl Auxiliaries {
    /// What code with the operation counts `used` (the sum over a module) needs, with `atan2`
    /// for its angles.
    pub fn of(used: &OpCounts, atan2: Atan2) -> Self {
        Self {
            sqrt: used.sqrt > 0,
            atan2: (used.atan2 > 0).then_some(atan2),
        }
    }
}

/// Why a [`Function`] cannot be printed. Generated functions are built by this crate, so each
/// is a bug of the model or of a printer's caller; one type for the IR and every printer.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum IrError {
    /// A name is not an identifier.
    #[error("function `{function}`: {what} `{name}` is not a valid identifier")]
    InvalidName {
        /// The function being printed.
        function: String,
        /// Which name (function, argument, field).
        what: &'static str,
        /// The offending name.
        name: String,
    },
    /// An argument name collides with a temporary (`tN`), a shim, or another argument.
    #[error("function `{function}`: argument name `{name}` is reserved or used twice")]
    ReservedName {
        /// The function being printed.
        function: String,
        /// The offending name.
        name: String,
    },
    /// A type (return type or struct type name) does not parse.
    #[error("function `{function}`: `{text}` is not a valid Rust type: {message}")]
    InvalidType {
        /// The function being printed.
        function: String,
        /// The text that failed to parse.
        text: String,
        /// The parser's message.
        message: String,
    },
    /// An output refers to a node that is not in the graph.
    #[error("function `{function}`: output node {node} is not in the graph")]
    UnknownNode {
        /// The function being printed.
        function: String,
        /// The offending node.
        node: NodeId,
    },
    /// An input node reads an argument the function does not have.
    #[error(
        "function `{function}`: input node {node} reads argument {arg}, but there are {count}"
    )]
    UnknownArgument {
        /// The function being printed.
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
        /// The function being printed.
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
    /// A constant is not finite in the precision of the code (an `f64` beyond `f32::MAX`).
    #[error(
        "function `{function}`: constant node {node} = {value:?} is not finite in {precision:?}"
    )]
    NotFinite {
        /// The function being printed.
        function: String,
        /// The constant node.
        node: NodeId,
        /// Its `f64` value.
        value: ConstBits,
        /// The precision of the code.
        precision: Precision,
    },
    /// The function does not return a struct (the C printer writes results through `out`).
    #[error("function `{function}`: the C backend needs a struct result, found {found}")]
    NotAStruct {
        /// The function being printed.
        function: String,
        /// What it returns instead.
        found: &'static str,
    },
    /// A tuple inside a result, which C has no type for.
    #[error("function `{function}`: field `{field}` is a tuple, which the C backend cannot write")]
    Tuple {
        /// The function being printed.
        function: String,
        /// The field.
        field: String,
    },
}
