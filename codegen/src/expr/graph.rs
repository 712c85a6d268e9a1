//! The expression DAG: a flat, hash-consed arena of [`Node`]s in topological order.
//!
//! Every node is created through a smart constructor ([`Graph::add`], [`Graph::mul`], ...) that
//! first puts the node in canonical form, then applies the rewrite rules the graph was created
//! with (the table of [`rules`](super::rules), handed over by [`Graph::new`]) until none fires,
//! and only then interns the result. Interning returns
//! the id of an equal node if one exists (hash-consing), so common subexpressions are shared by
//! construction. Children are always created before their parents, so the arena order is a
//! topological order and emission can simply walk it.
//!
//! # Constants are always finite
//!
//! [`Graph::constant`] panics on NaN or an infinity: a non-finite constant in generated code is
//! a bug of the model. Constant folding never produces one: an operation on constants whose
//! result would not be finite (`1/0`, `sqrt(-1)`, overflow) is *not* folded and stays an
//! operation, so the generated code behaves exactly as IEEE arithmetic on the unsimplified
//! expression would.

use std::collections::HashMap;
use std::fmt;

/// The replacement proposed by a rule: a small term over existing nodes and new constants,
/// built bottom-up through the smart constructors (so it is simplified as well).
#[derive(Clone, Debug, PartialEq)]
pub enum Rewrite {
    /// An existing node.
    Id(NodeId),
    /// A constant (always finite).
    Const(f64),
    /// `a + b`.
    Add(Box<Rewrite>, Box<Rewrite>),
    /// `a - b`.
    Sub(Box<Rewrite>, Box<Rewrite>),
    /// `a * b`.
    Mul(Box<Rewrite>, Box<Rewrite>),
    /// `a / b`.
    Div(Box<Rewrite>, Box<Rewrite>),
    /// `-a`.
    Neg(Box<Rewrite>),
}

impl From<NodeId> for Rewrite {
    fn from(id: NodeId) -> Self {
        Rewrite::Id(id)
    }
}

/// A named local rewrite rule.
#[derive(Clone, Copy)]
pub struct Rule {
    /// Name of the rule (its unit test has the same name).
    pub name: &'static str,
    /// One-line description, for documentation and debugging.
    pub doc: &'static str,
    /// Proposes a replacement for a canonical candidate node, or `None` if the rule does not
    /// apply.
    pub apply: fn(&Graph, &Node) -> Option<Rewrite>,
}

impl std::fmt::Debug for Rule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Rule").field("name", &self.name).finish()
    }
}

/// Index of a node in a [`Graph`] arena.
///
/// Ids are ordered like the arena: a node's operands always have smaller ids than the node.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(u32);

impl NodeId {
    /// Position of the node in the arena (`0..graph.len()`).
    pub fn index(self) -> usize {
        self.0 as usize
    }

    /// The id at position `index` of an arena (the inverse of [`NodeId::index`]), for passes
    /// that walk a snapshot of the nodes by position.
    ///
    /// # Panics
    /// If `index` exceeds `u32::MAX` (no graph is that large).
    pub(crate) fn from_index(index: usize) -> Self {
        NodeId(u32::try_from(index).expect("NodeId: index beyond u32::MAX"))
    }
}

impl fmt::Display for NodeId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "n{}", self.0)
    }
}

/// A finite `f64` made hashable through its bits, with `-0.0` normalised to `+0.0`.
///
/// Normalising the sign of zero on purpose makes `0.0` and `-0.0` one node, so the rules that
/// recognise zero see both. Only finite values can be represented.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct ConstBits(u64);

impl ConstBits {
    /// Wraps a finite value; `None` for NaN and infinities.
    pub fn new(value: f64) -> Option<Self> {
        if !value.is_finite() {
            return None;
        }
        // `-0.0 + 0.0 == +0.0` and every other value is unchanged.
        Some(ConstBits((value + 0.0).to_bits()))
    }

    /// The wrapped value.
    pub fn value(self) -> f64 {
        f64::from_bits(self.0)
    }

    /// The IEEE 754 bits of the value (never those of `-0.0`).
    pub fn bits(self) -> u64 {
        self.0
    }
}

impl fmt::Debug for ConstBits {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}", self.value())
    }
}

/// A constant whose value depends on the number type of the generated code. The graph records
/// which of its constants are such (created by [`Graph::type_constant`]) so that every backend
/// resolves them by name ([`crate::ir::Precision::constant`]), never by recognising a value. In
/// the arena, and in the graph's own `f64` evaluation, it is its `f64` value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TypeConstant {
    /// The largest power of two of the type: 2^1023 in `f64`, 2^127 in `f32`. The factor of
    /// the model's saturating wrap of angles (`model::angle`), whose argument holds in either
    /// type with that type's ulp of pi.
    Saturation,
}

impl TypeConstant {
    /// The value in `f64` code (and in the arena).
    pub fn f64_value(self) -> f64 {
        match self {
            TypeConstant::Saturation => f64::from_bits(0x7fe0_0000_0000_0000), // 2^1023
        }
    }

    /// The value in `f32` code.
    pub fn f32_value(self) -> f32 {
        match self {
            TypeConstant::Saturation => f32::from_bits(0x7f00_0000), // 2^127
        }
    }
}

/// One node of the expression graph. Operands are ids of earlier nodes of the same graph.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A finite constant.
    Const(ConstBits),
    /// Element `index` of the function argument number `arg` (arguments are `&[f64; N]`).
    Input {
        /// Position of the argument in the function signature.
        arg: u16,
        /// Element of the argument array.
        index: u16,
    },
    /// `a + b` (commutative: canonical operand order, see [`Graph::add`]).
    Add(NodeId, NodeId),
    /// `a - b`.
    Sub(NodeId, NodeId),
    /// `a * b` (commutative: canonical operand order, see [`Graph::mul`]).
    Mul(NodeId, NodeId),
    /// `a / b`.
    Div(NodeId, NodeId),
    /// `-a`.
    Neg(NodeId),
    /// `sqrt(a)`.
    Sqrt(NodeId),
    /// `atan2(y, x)`, operands in that order.
    Atan2(NodeId, NodeId),
}

impl Node {
    /// The operands of the node, in order (none for constants and inputs).
    pub fn operands(&self) -> impl Iterator<Item = NodeId> {
        let pair = match *self {
            Node::Const(_) | Node::Input { .. } => [None, None],
            Node::Neg(a) | Node::Sqrt(a) => [Some(a), None],
            Node::Add(a, b)
            | Node::Sub(a, b)
            | Node::Mul(a, b)
            | Node::Div(a, b)
            | Node::Atan2(a, b) => [Some(a), Some(b)],
        };
        pair.into_iter().flatten()
    }

    /// The constant value, if the node is a constant.
    pub fn const_value(&self) -> Option<f64> {
        match self {
            Node::Const(c) => Some(c.value()),
            _ => None,
        }
    }
}

/// Error of [`Graph::try_eval`]: an input node refers to a missing argument or element.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("input node {node} reads element {index} of argument {arg}, which was not provided")]
pub struct EvalError {
    /// The input node.
    pub node: NodeId,
    /// Argument number it reads.
    pub arg: u16,
    /// Element it reads.
    pub index: u16,
}

/// Bound on the nesting of rewrites triggered by one smart-constructor call. The rules strictly
/// simplify, so real chains are a handful of steps; reaching the bound means a rule cycle.
const MAX_REWRITE_DEPTH: u32 = 256;

/// An expression DAG in a flat arena, hash-consed and kept in simplified canonical form.
///
/// The lookup map is used only to find existing nodes, never iterated, so everything derived
/// from a graph (evaluation order, emitted code) depends only on the order of construction.
#[derive(Clone)]
pub struct Graph {
    nodes: Vec<Node>,
    lookup: HashMap<Node, NodeId>,
    /// The rewrite rules of the smart constructors, tried in order.
    rules: &'static [Rule],
    /// Constants whose value depends on the number type of the code (see [`TypeConstant`]).
    type_constants: Vec<(NodeId, TypeConstant)>,
}

impl fmt::Debug for Graph {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // Only the arena: printing the map would show a nondeterministic order.
        f.debug_map()
            .entries(self.nodes.iter().enumerate())
            .finish()
    }
}

impl Graph {
    /// An empty graph whose smart constructors apply `rules` (in order, the first that fires
    /// wins): [`super::rules::RULES`] for the model, `&[]` for a graph that only interns.
    pub fn new(rules: &'static [Rule]) -> Self {
        Self {
            nodes: Vec::new(),
            lookup: HashMap::new(),
            rules,
            type_constants: Vec::new(),
        }
    }

    /// Number of nodes in the arena (live or not).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True if the graph has no node.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node with id `id`.
    ///
    /// # Panics
    /// If `id` does not belong to this graph.
    pub fn node(&self, id: NodeId) -> Node {
        self.nodes[id.index()]
    }

    /// All nodes in arena (topological) order; `nodes()[id.index()] == node(id)`.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// Ids of all nodes in arena order.
    pub fn ids(&self) -> impl Iterator<Item = NodeId> {
        (0..self.nodes.len()).map(|i| NodeId(i as u32))
    }

    /// The value of `id` if it is a constant node.
    pub fn const_value(&self, id: NodeId) -> Option<f64> {
        self.node(id).const_value()
    }

    /// True if `id` is the constant `value` (compared after `-0.0` normalisation).
    pub fn is_const(&self, id: NodeId, value: f64) -> bool {
        self.const_value(id) == Some(value + 0.0)
    }

    /// The id of a node equal to `node` (after canonical operand ordering), if one exists.
    ///
    /// No rule is applied: this answers "is exactly this node already in the arena".
    pub fn find(&self, node: &Node) -> Option<NodeId> {
        self.lookup.get(&self.canonical(*node)).copied()
    }

    /// The constant `value`.
    ///
    /// # Panics
    /// If `value` is NaN or infinite: generated code never contains a non-finite constant.
    pub fn constant(&mut self, value: f64) -> NodeId {
        match ConstBits::new(value) {
            Some(bits) => self.intern(Node::Const(bits)),
            None => panic!(
                "Graph::constant: non-finite constant {value:?}; the model produced a NaN or an \
                 infinity where a finite number was expected"
            ),
        }
    }

    /// The constant `kind` (its `f64` value), recorded as depending on the number type: the
    /// backends write it as [`TypeConstant::f32_value`] in `f32` code. Hash-consing makes it
    /// one node with any equal constant, which then means `kind` too.
    pub fn type_constant(&mut self, kind: TypeConstant) -> NodeId {
        let id = self.constant(kind.f64_value());
        if self.type_constant_of(id).is_none() {
            self.type_constants.push((id, kind));
        }
        id
    }

    /// What constant node `id` stands for, if it was created by [`Graph::type_constant`].
    pub fn type_constant_of(&self, id: NodeId) -> Option<TypeConstant> {
        self.type_constants
            .iter()
            .find(|(c, _)| *c == id)
            .map(|&(_, kind)| kind)
    }

    /// Element `index` of function argument `arg`.
    pub fn input(&mut self, arg: u16, index: u16) -> NodeId {
        self.intern(Node::Input { arg, index })
    }

    /// `a + b`, simplified; `a + b` and `b + a` are the same node.
    pub fn add(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.make(Node::Add(a, b), 0)
    }

    /// `a - b`, simplified.
    pub fn sub(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.make(Node::Sub(a, b), 0)
    }

    /// `a * b`, simplified; `a * b` and `b * a` are the same node.
    pub fn mul(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.make(Node::Mul(a, b), 0)
    }

    /// `a / b`, simplified.
    pub fn div(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.make(Node::Div(a, b), 0)
    }

    /// `-a`, simplified.
    pub fn neg(&mut self, a: NodeId) -> NodeId {
        self.make(Node::Neg(a), 0)
    }

    /// `sqrt(a)`, simplified.
    pub fn sqrt(&mut self, a: NodeId) -> NodeId {
        self.make(Node::Sqrt(a), 0)
    }

    /// `atan2(y, x)`, simplified.
    pub fn atan2(&mut self, y: NodeId, x: NodeId) -> NodeId {
        self.make(Node::Atan2(y, x), 0)
    }

    /// Builds a rewrite result through the smart constructors (so it is simplified too).
    pub fn build(&mut self, rewrite: Rewrite) -> NodeId {
        self.build_at(rewrite, 0)
    }

    /// Canonical operand order of commutative nodes: a constant operand first, otherwise the
    /// smaller id first.
    pub fn canonical(&self, node: Node) -> Node {
        let key = |id: NodeId| (self.const_value(id).is_none(), id);
        match node {
            Node::Add(a, b) if key(b) < key(a) => Node::Add(b, a),
            Node::Mul(a, b) if key(b) < key(a) => Node::Mul(b, a),
            other => other,
        }
    }

    /// Marks the nodes reachable from `roots`: `live[id.index()]` is true for the roots and
    /// everything they depend on.
    pub fn live_nodes(&self, roots: impl IntoIterator<Item = NodeId>) -> Vec<bool> {
        let mut live = vec![false; self.nodes.len()];
        for root in roots {
            live[root.index()] = true;
        }
        // Operands precede their users, so one backward sweep reaches everything.
        for i in (0..self.nodes.len()).rev() {
            if live[i] {
                for operand in self.nodes[i].operands() {
                    live[operand.index()] = true;
                }
            }
        }
        live
    }

    /// Evaluates every node in arena order; `result[id.index()]` is the value of `id`.
    ///
    /// `args[arg][index]` is the value of `Input { arg, index }`. Uses `f64::sqrt` and
    /// `f64::atan2`, like the `Std` backend of the emitted code.
    ///
    /// # Panics
    /// If an input node reads an argument or element that `args` does not provide.
    pub fn eval(&self, args: &[&[f64]]) -> Vec<f64> {
        match self.try_eval(args) {
            Ok(values) => values,
            Err(e) => panic!("Graph::eval: {e}"),
        }
    }

    /// Like [`Graph::eval`] with `atan2` in place of `f64::atan2`: the values of code emitted
    /// with another `atan2` (the branch-free one of [`crate::emit::atan2`], say).
    ///
    /// # Panics
    /// If an input node reads an argument or element that `args` does not provide.
    pub fn eval_with_atan2(&self, args: &[&[f64]], atan2: fn(f64, f64) -> f64) -> Vec<f64> {
        match self.try_eval_with(args, atan2) {
            Ok(values) => values,
            Err(e) => panic!("Graph::eval_with_atan2: {e}"),
        }
    }

    /// Like [`Graph::eval`], with an error instead of a panic for missing inputs.
    pub fn try_eval(&self, args: &[&[f64]]) -> Result<Vec<f64>, EvalError> {
        self.try_eval_with(args, f64::atan2)
    }

    fn try_eval_with(
        &self,
        args: &[&[f64]],
        atan2: fn(f64, f64) -> f64,
    ) -> Result<Vec<f64>, EvalError> {
        let mut v: Vec<f64> = Vec::with_capacity(self.nodes.len());
        for (i, node) in self.nodes.iter().enumerate() {
            let x = match *node {
                Node::Const(c) => c.value(),
                Node::Input { arg, index } => args
                    .get(usize::from(arg))
                    .and_then(|a| a.get(usize::from(index)))
                    .copied()
                    .ok_or(EvalError {
                        node: NodeId(i as u32),
                        arg,
                        index,
                    })?,
                Node::Add(a, b) => v[a.index()] + v[b.index()],
                Node::Sub(a, b) => v[a.index()] - v[b.index()],
                Node::Mul(a, b) => v[a.index()] * v[b.index()],
                Node::Div(a, b) => v[a.index()] / v[b.index()],
                Node::Neg(a) => -v[a.index()],
                Node::Sqrt(a) => f64::sqrt(v[a.index()]),
                Node::Atan2(y, x) => atan2(v[y.index()], v[x.index()]),
            };
            v.push(x);
        }
        Ok(v)
    }

    /// Canonicalises `node`, applies the first rule that fires (recursively), else interns it.
    fn make(&mut self, node: Node, depth: u32) -> NodeId {
        for operand in node.operands() {
            assert!(
                operand.index() < self.nodes.len(),
                "Graph: operand {operand} of {node:?} does not belong to this graph"
            );
        }
        let node = self.canonical(node);
        // Interned nodes are already in normal form: the rules depend only on the structure
        // of the operands, which never changes.
        if let Some(&id) = self.lookup.get(&node) {
            return id;
        }
        for rule in self.rules {
            if let Some(rewrite) = (rule.apply)(self, &node) {
                return self.build_at(rewrite, depth + 1);
            }
        }
        self.intern(node)
    }

    fn build_at(&mut self, rewrite: Rewrite, depth: u32) -> NodeId {
        assert!(
            depth <= MAX_REWRITE_DEPTH,
            "Graph: rewrite rules did not terminate (cycle between rules in rules.rs)"
        );
        match rewrite {
            Rewrite::Id(id) => id,
            Rewrite::Const(value) => self.constant(value),
            Rewrite::Neg(a) => {
                let a = self.build_at(*a, depth);
                self.make(Node::Neg(a), depth)
            }
            Rewrite::Add(a, b) => {
                let (a, b) = (self.build_at(*a, depth), self.build_at(*b, depth));
                self.make(Node::Add(a, b), depth)
            }
            Rewrite::Sub(a, b) => {
                let (a, b) = (self.build_at(*a, depth), self.build_at(*b, depth));
                self.make(Node::Sub(a, b), depth)
            }
            Rewrite::Mul(a, b) => {
                let (a, b) = (self.build_at(*a, depth), self.build_at(*b, depth));
                self.make(Node::Mul(a, b), depth)
            }
            Rewrite::Div(a, b) => {
                let (a, b) = (self.build_at(*a, depth), self.build_at(*b, depth));
                self.make(Node::Div(a, b), depth)
            }
        }
    }

    /// Adds `node` as is (it must already be canonical and simplified), or returns the id of
    /// the equal node.
    fn intern(&mut self, node: Node) -> NodeId {
        if let Some(&id) = self.lookup.get(&node) {
            return id;
        }
        let id = NodeId(u32::try_from(self.nodes.len()).expect("Graph: more than u32::MAX nodes"));
        self.nodes.push(node);
        self.lookup.insert(node, id);
        id
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::rules::RULES;

    #[test]
    fn the_graph_applies_the_rules_it_was_handed() {
        let mut plain = Graph::new(&[]);
        let x = plain.input(0, 0);
        let one = plain.constant(1.0);
        let product = plain.mul(one, x);
        assert_eq!(
            plain.node(product),
            Node::Mul(one, x),
            "no rules, no rewrite"
        );
        let mut g = Graph::new(RULES);
        let x = g.input(0, 0);
        let one = g.constant(1.0);
        assert_eq!(g.mul(one, x), x, "mul_one of RULES");
    }

    #[test]
    fn same_node_twice_gives_one_id() {
        let mut g = Graph::new(RULES);
        let x = g.input(0, 0);
        let y = g.input(0, 1);
        let a = g.mul(x, y);
        let b = g.mul(x, y);
        assert_eq!(a, b);
        assert_eq!(g.input(0, 0), x);
        assert_eq!(g.constant(0.25), g.constant(0.25));
        assert_eq!(g.len(), 4);
    }

    #[test]
    fn commutative_operations_are_one_node() {
        let mut g = Graph::new(RULES);
        let x = g.input(0, 0);
        let y = g.input(1, 0);
        assert_eq!(g.add(x, y), g.add(y, x));
        assert_eq!(g.mul(x, y), g.mul(y, x));
        assert_ne!(g.sub(x, y), g.sub(y, x));
        let c = g.constant(3.0);
        let m = g.mul(y, c);
        assert_eq!(g.node(m), Node::Mul(c, y), "constant operand comes first");
    }

    #[test]
    fn type_constants_are_recorded_and_plain_equal_values_are_not() {
        let mut g = Graph::new(RULES);
        let plain = g.constant(0.5);
        assert_eq!(g.type_constant_of(plain), None);
        let s = g.type_constant(TypeConstant::Saturation);
        assert_eq!(g.const_value(s), Some(2f64.powi(1023)));
        assert_eq!(g.type_constant_of(s), Some(TypeConstant::Saturation));
        assert_eq!(g.type_constant(TypeConstant::Saturation), s);
        assert_eq!(TypeConstant::Saturation.f32_value(), 2f32.powi(127));
        let mut other = Graph::new(RULES);
        let big = other.constant(2f64.powi(1023));
        assert_eq!(
            other.type_constant_of(big),
            None,
            "only what the model names"
        );
    }

    #[test]
    fn negative_zero_is_normalised_to_positive_zero() {
        let mut g = Graph::new(RULES);
        let a = g.constant(-0.0);
        let b = g.constant(0.0);
        assert_eq!(a, b);
        assert_eq!(g.const_value(a).map(f64::to_bits), Some(0.0f64.to_bits()));
        assert!(ConstBits::new(f64::NAN).is_none());
        assert!(ConstBits::new(f64::INFINITY).is_none());
    }

    #[test]
    #[should_panic(expected = "non-finite constant")]
    fn nan_constant_panics() {
        Graph::new(RULES).constant(f64::NAN);
    }

    #[test]
    fn folding_that_would_be_non_finite_keeps_the_operation() {
        let mut g = Graph::new(RULES);
        let one = g.constant(1.0);
        let zero = g.constant(0.0);
        let minus = g.constant(-4.0);
        let d = g.div(one, zero);
        assert_eq!(g.node(d), Node::Div(one, zero));
        let s = g.sqrt(minus);
        assert_eq!(g.node(s), Node::Sqrt(minus));
        let big = g.constant(1e300);
        let p = g.mul(big, big);
        assert_eq!(g.node(p), Node::Mul(big, big));
        let v = g.eval(&[]);
        assert!(v[d.index()].is_infinite() && v[s.index()].is_nan());
    }

    #[test]
    fn arena_is_topologically_ordered() {
        let mut g = Graph::new(RULES);
        let x = g.input(0, 0);
        let y = g.input(0, 1);
        let s = g.add(x, y);
        let r = g.sqrt(s);
        let t = g.atan2(r, x);
        let _ = g.div(t, y);
        for id in g.ids() {
            for operand in g.node(id).operands() {
                assert!(operand < id, "{operand} used by {id}");
            }
        }
    }

    #[test]
    fn eval_agrees_with_hand_computation() {
        let mut g = Graph::new(RULES);
        let x = g.input(0, 0);
        let y = g.input(0, 1);
        let z = g.input(1, 0);
        let xy = g.mul(x, y);
        let s = g.sub(xy, z);
        let half = g.constant(0.5);
        let q = g.div(s, half);
        let n = g.neg(q);
        let two = g.constant(2.0);
        let r = g.sqrt(two);
        let a = g.atan2(y, x);
        let sum = g.add(n, r);
        let v = g.eval(&[&[3.0, -2.0], &[1.5]]);
        assert_eq!(v[xy.index()], -6.0);
        assert_eq!(v[s.index()], -7.5);
        assert_eq!(v[q.index()], -15.0);
        assert_eq!(v[n.index()], 15.0);
        assert_eq!(v[r.index()], 2.0f64.sqrt());
        assert_eq!(v[a.index()], (-2.0f64).atan2(3.0));
        assert_eq!(v[sum.index()], 15.0 + 2.0f64.sqrt());
    }

    #[test]
    fn eval_reports_missing_inputs() {
        let mut g = Graph::new(RULES);
        let x = g.input(1, 2);
        let err = g.try_eval(&[&[1.0]]).unwrap_err();
        assert_eq!(
            err,
            EvalError {
                node: x,
                arg: 1,
                index: 2
            }
        );
    }

    #[test]
    fn live_nodes_follow_operands_only() {
        let mut g = Graph::new(RULES);
        let x = g.input(0, 0);
        let y = g.input(0, 1);
        let dead = g.mul(x, y);
        let s = g.add(x, y);
        let live = g.live_nodes([s]);
        assert!(live[x.index()] && live[y.index()] && live[s.index()]);
        assert!(!live[dead.index()]);
    }
}
