//! Simplification: a named table of local rewrite rules, applied by the smart constructors of
//! [`Graph`] until none fires. The table is handed to the graph when it is created
//! (`Graph::new(RULES)`, as [`super::sym::Builder`] does): the graph knows the shape of a rule
//! ([`Rule`], [`Rewrite`]), not this module.
//!
//! A rule looks at one candidate node (already in canonical operand order, operands already
//! simplified) and the structure of its operands, and proposes a replacement [`Rewrite`]. The
//! first rule of [`RULES`] that fires wins; its result is built through the smart constructors,
//! so it is simplified in turn. Rules depend only on the structure of the operands, never on
//! which other nodes exist, so an interned node is always in normal form.
//!
//! # Goals and numerical contract
//!
//! The goal is the fewest arithmetic operations in the emitted code, negations included:
//! identities vanish, and negations are pushed towards the root of the expression where they are
//! absorbed by a subtraction, an addition or a constant factor. Every rule is exact in IEEE
//! arithmetic for finite operands up to the sign of a zero result (`0 + x -> x` keeps a
//! `-0.0` that IEEE addition turns into `+0.0`; `0 * x -> 0` drops the sign of a negative `x`:
//! nothing in the model depends on the sign of a zero, and the reported angles do not rely
//! on it either), except `mul_const_mul_const`, which merges two constant
//! factors (one rounding moves, the result stays within a couple of ulps). General sums and
//! products are never reassociated. The identities `x * 0 = 0`, `0 / x = 0`, `x - x = 0` and
//! `x / x = 1` assume finite operands (and a nonzero `x` for the division): the model never
//! relies on infinities or NaN propagating.
//!
//! # Normal form the model author can rely on
//!
//! - A commutative node has its constant operand first (`Mul(c, x)`, `Add(c, x)`), otherwise
//!   the operand with the smaller id first.
//! - No operand of a multiplication or division by a constant is a negation, and no constant
//!   factor is `0`, `1` or `-1`; a negated product with a constant factor carries the sign in
//!   the constant.
//! - No operand of an addition or subtraction is a negation and no operand is the constant `0`;
//!   a negative constant is subtracted (`x - 0.5`), never added. A product with a negative
//!   constant factor is added or subtracted as the product with the positive factor
//!   (`a + (-0.5) x` is `a - 0.5 x`), so `0.5 x` is shared with other uses; only the first
//!   operand of a subtraction can still be such a product (`(-0.5) x - 0.8 y`).
//! - A negation never wraps a negation, a subtraction, a constant, or a product/quotient with a
//!   constant operand.

use super::graph::{Graph, Node, NodeId};
pub use super::graph::{Rewrite, Rule};

fn add(a: impl Into<Rewrite>, b: impl Into<Rewrite>) -> Rewrite {
    Rewrite::Add(Box::new(a.into()), Box::new(b.into()))
}

fn sub(a: impl Into<Rewrite>, b: impl Into<Rewrite>) -> Rewrite {
    Rewrite::Sub(Box::new(a.into()), Box::new(b.into()))
}

fn mul(a: impl Into<Rewrite>, b: impl Into<Rewrite>) -> Rewrite {
    Rewrite::Mul(Box::new(a.into()), Box::new(b.into()))
}

fn div(a: impl Into<Rewrite>, b: impl Into<Rewrite>) -> Rewrite {
    Rewrite::Div(Box::new(a.into()), Box::new(b.into()))
}

fn neg(a: impl Into<Rewrite>) -> Rewrite {
    Rewrite::Neg(Box::new(a.into()))
}

/// All rules, in the order they are tried.
pub static RULES: &[Rule] = &[
    Rule {
        name: "constant_fold",
        doc: "an operation on constants is a constant, when the result is finite",
        apply: constant_fold,
    },
    // Additions (constant operand first).
    Rule {
        name: "add_zero",
        doc: "0 + x -> x",
        apply: add_zero,
    },
    Rule {
        name: "add_neg_const",
        doc: "(-c) + x -> x - c",
        apply: add_neg_const,
    },
    Rule {
        name: "add_neg",
        doc: "a + (-b) -> a - b, (-a) + b -> b - a",
        apply: add_neg,
    },
    Rule {
        name: "add_neg_const_mul",
        doc: "a + (-c) * x -> a - c * x (positive constant factors share more products)",
        apply: add_neg_const_mul,
    },
    // Subtractions.
    Rule {
        name: "sub_zero",
        doc: "x - 0 -> x",
        apply: sub_zero,
    },
    Rule {
        name: "zero_sub",
        doc: "0 - x -> -x",
        apply: zero_sub,
    },
    Rule {
        name: "sub_self",
        doc: "x - x -> 0",
        apply: sub_self,
    },
    Rule {
        name: "sub_neg_const",
        doc: "x - (-c) -> c + x",
        apply: sub_neg_const,
    },
    Rule {
        name: "sub_neg_rhs",
        doc: "a - (-b) -> a + b",
        apply: sub_neg_rhs,
    },
    Rule {
        name: "sub_neg_lhs",
        doc: "(-a) - b -> -(a + b)",
        apply: sub_neg_lhs,
    },
    Rule {
        name: "sub_neg_const_mul",
        doc: "a - (-c) * x -> a + c * x",
        apply: sub_neg_const_mul,
    },
    // Multiplications (constant operand first).
    Rule {
        name: "mul_zero",
        doc: "0 * x -> 0",
        apply: mul_zero,
    },
    Rule {
        name: "mul_one",
        doc: "1 * x -> x",
        apply: mul_one,
    },
    Rule {
        name: "mul_minus_one",
        doc: "(-1) * x -> -x",
        apply: mul_minus_one,
    },
    Rule {
        name: "mul_const_neg",
        doc: "c * (-x) -> (-c) * x",
        apply: mul_const_neg,
    },
    Rule {
        name: "mul_const_mul_const",
        doc: "c1 * (c2 * x) -> (c1 * c2) * x, when c1 * c2 is a normal number",
        apply: mul_const_mul_const,
    },
    Rule {
        name: "mul_neg_neg",
        doc: "(-a) * (-b) -> a * b",
        apply: mul_neg_neg,
    },
    Rule {
        name: "mul_neg",
        doc: "(-a) * b -> -(a * b), a * (-b) -> -(a * b)",
        apply: mul_neg,
    },
    // Divisions.
    Rule {
        name: "div_one",
        doc: "x / 1 -> x",
        apply: div_one,
    },
    Rule {
        name: "div_minus_one",
        doc: "x / (-1) -> -x",
        apply: div_minus_one,
    },
    Rule {
        name: "zero_div",
        doc: "0 / x -> 0",
        apply: zero_div,
    },
    Rule {
        name: "div_self",
        doc: "x / x -> 1",
        apply: div_self,
    },
    Rule {
        name: "div_pow2",
        doc: "x / c -> (1 / c) * x when c is a power of two (exact)",
        apply: div_pow2,
    },
    Rule {
        name: "div_neg_neg",
        doc: "(-a) / (-b) -> a / b",
        apply: div_neg_neg,
    },
    Rule {
        name: "div_neg",
        doc: "(-a) / b -> -(a / b), a / (-b) -> -(a / b)",
        apply: div_neg,
    },
    // Negations.
    Rule {
        name: "neg_neg",
        doc: "-(-x) -> x",
        apply: neg_neg,
    },
    Rule {
        name: "neg_sub",
        doc: "-(a - b) -> b - a",
        apply: neg_sub,
    },
    Rule {
        name: "neg_const_add",
        doc: "-(c + x) -> (-c) - x",
        apply: neg_const_add,
    },
    Rule {
        name: "neg_const_mul",
        doc: "-(c * x) -> (-c) * x",
        apply: neg_const_mul,
    },
    Rule {
        name: "neg_const_div",
        doc: "-(x / c) -> x / (-c); -(c / x) stays, so that c / x is shared (a division costs \
              ten negations)",
        apply: neg_const_div,
    },
];

/// Looks a rule up by name.
pub fn rule(name: &str) -> Option<&'static Rule> {
    RULES.iter().find(|r| r.name == name)
}

/// The operand of `id` if it is a negation.
fn negated(g: &Graph, id: NodeId) -> Option<NodeId> {
    match g.node(id) {
        Node::Neg(x) => Some(x),
        _ => None,
    }
}

/// `Some(Rewrite::Const(v))` if `v` is finite.
fn finite(v: f64) -> Option<Rewrite> {
    v.is_finite().then_some(Rewrite::Const(v))
}

fn constant_fold(g: &Graph, n: &Node) -> Option<Rewrite> {
    let c = |id: NodeId| g.const_value(id);
    match *n {
        Node::Add(a, b) => finite(c(a)? + c(b)?),
        Node::Sub(a, b) => finite(c(a)? - c(b)?),
        Node::Mul(a, b) => finite(c(a)? * c(b)?),
        Node::Div(a, b) => finite(c(a)? / c(b)?),
        Node::Neg(a) => finite(-c(a)?),
        Node::Sqrt(a) => finite(c(a)?.sqrt()),
        // libm, not the platform's atan2, so that folding gives the same bits everywhere.
        Node::Atan2(y, x) => finite(libm::atan2(c(y)?, c(x)?)),
        Node::Const(_) | Node::Input { .. } => None,
    }
}

fn add_zero(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Add(a, x) if g.is_const(a, 0.0) => Some(x.into()),
        _ => None,
    }
}

fn add_neg_const(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Add(a, x) => {
            let c = g.const_value(a)?;
            (c < 0.0).then(|| sub(x, Rewrite::Const(-c)))
        }
        _ => None,
    }
}

fn add_neg(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Add(a, b) => {
            if let Some(b) = negated(g, b) {
                Some(sub(a, b))
            } else {
                negated(g, a).map(|a| sub(b, a))
            }
        }
        _ => None,
    }
}

/// `(c, x)` if `id` is `c * x` with a negative constant `c`.
fn negative_const_product(g: &Graph, id: NodeId) -> Option<(f64, NodeId)> {
    match g.node(id) {
        Node::Mul(a, x) => g.const_value(a).filter(|&c| c < 0.0).map(|c| (c, x)),
        _ => None,
    }
}

fn add_neg_const_mul(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Add(a, b) => {
            if let Some((c, x)) = negative_const_product(g, b) {
                Some(sub(a, mul(Rewrite::Const(-c), x)))
            } else {
                negative_const_product(g, a).map(|(c, x)| sub(b, mul(Rewrite::Const(-c), x)))
            }
        }
        _ => None,
    }
}

fn sub_neg_const_mul(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Sub(a, b) => {
            negative_const_product(g, b).map(|(c, x)| add(a, mul(Rewrite::Const(-c), x)))
        }
        _ => None,
    }
}

fn sub_zero(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Sub(x, b) if g.is_const(b, 0.0) => Some(x.into()),
        _ => None,
    }
}

fn zero_sub(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Sub(a, x) if g.is_const(a, 0.0) => Some(neg(x)),
        _ => None,
    }
}

fn sub_self(_: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Sub(a, b) if a == b => Some(Rewrite::Const(0.0)),
        _ => None,
    }
}

fn sub_neg_const(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Sub(x, b) => {
            let c = g.const_value(b)?;
            (c < 0.0).then(|| add(Rewrite::Const(-c), x))
        }
        _ => None,
    }
}

fn sub_neg_rhs(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Sub(a, b) => negated(g, b).map(|b| add(a, b)),
        _ => None,
    }
}

fn sub_neg_lhs(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Sub(a, b) => negated(g, a).map(|a| neg(add(a, b))),
        _ => None,
    }
}

fn mul_zero(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Mul(a, _) if g.is_const(a, 0.0) => Some(Rewrite::Const(0.0)),
        _ => None,
    }
}

fn mul_one(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Mul(a, x) if g.is_const(a, 1.0) => Some(x.into()),
        _ => None,
    }
}

fn mul_minus_one(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Mul(a, x) if g.is_const(a, -1.0) => Some(neg(x)),
        _ => None,
    }
}

fn mul_const_neg(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Mul(a, b) => {
            let c = g.const_value(a)?;
            negated(g, b).map(|x| mul(Rewrite::Const(-c), x))
        }
        _ => None,
    }
}

fn mul_const_mul_const(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Mul(a, b) => {
            let c1 = g.const_value(a)?;
            let Node::Mul(b1, x) = g.node(b) else {
                return None;
            };
            let c = c1 * g.const_value(b1)?;
            c.is_normal().then(|| mul(Rewrite::Const(c), x))
        }
        _ => None,
    }
}

fn mul_neg_neg(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Mul(a, b) => Some(mul(negated(g, a)?, negated(g, b)?)),
        _ => None,
    }
}

fn mul_neg(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Mul(a, b) => {
            if let Some(a) = negated(g, a) {
                Some(neg(mul(a, b)))
            } else {
                negated(g, b).map(|b| neg(mul(a, b)))
            }
        }
        _ => None,
    }
}

fn div_one(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Div(x, b) if g.is_const(b, 1.0) => Some(x.into()),
        _ => None,
    }
}

fn div_minus_one(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Div(x, b) if g.is_const(b, -1.0) => Some(neg(x)),
        _ => None,
    }
}

fn zero_div(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Div(a, _) if g.is_const(a, 0.0) => Some(Rewrite::Const(0.0)),
        _ => None,
    }
}

fn div_self(_: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Div(a, b) if a == b => Some(Rewrite::Const(1.0)),
        _ => None,
    }
}

/// `1 / c` if `c` is `±2^k` and its reciprocal is a normal number (so `x / c == x * (1 / c)`
/// exactly for every `x`).
fn exact_reciprocal(c: f64) -> Option<f64> {
    const MANTISSA: u64 = (1 << 52) - 1;
    let r = 1.0 / c;
    (c.is_normal() && r.is_normal() && c.to_bits() & MANTISSA == 0).then_some(r)
}

fn div_pow2(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Div(x, b) => {
            let r = exact_reciprocal(g.const_value(b)?)?;
            Some(mul(Rewrite::Const(r), x))
        }
        _ => None,
    }
}

fn div_neg_neg(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Div(a, b) => Some(div(negated(g, a)?, negated(g, b)?)),
        _ => None,
    }
}

fn div_neg(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Div(a, b) => {
            if let Some(a) = negated(g, a) {
                Some(neg(div(a, b)))
            } else {
                negated(g, b).map(|b| neg(div(a, b)))
            }
        }
        _ => None,
    }
}

fn neg_neg(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Neg(a) => negated(g, a).map(Rewrite::Id),
        _ => None,
    }
}

fn neg_sub(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Neg(a) => match g.node(a) {
            Node::Sub(x, y) => Some(sub(y, x)),
            _ => None,
        },
        _ => None,
    }
}

fn neg_const_add(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Neg(a) => match g.node(a) {
            Node::Add(c, x) => Some(sub(Rewrite::Const(-g.const_value(c)?), x)),
            _ => None,
        },
        _ => None,
    }
}

fn neg_const_mul(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Neg(a) => match g.node(a) {
            Node::Mul(c, x) => Some(mul(Rewrite::Const(-g.const_value(c)?), x)),
            _ => None,
        },
        _ => None,
    }
}

fn neg_const_div(g: &Graph, n: &Node) -> Option<Rewrite> {
    match *n {
        Node::Neg(a) => match g.node(a) {
            // Not -(c / x) -> (-c) / x: when c / x is used elsewhere too, as 1 / sqrt(..)
            // is, that would add a second division to save a negation.
            Node::Div(x, y) => g.const_value(y).map(|c| div(x, Rewrite::Const(-c))),
            _ => None,
        },
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A graph with three inputs `x`, `y`, `z` (argument 0, elements 0..3).
    fn setup() -> (Graph, NodeId, NodeId, NodeId) {
        let mut g = Graph::new(RULES);
        let x = g.input(0, 0);
        let y = g.input(0, 1);
        let z = g.input(0, 2);
        (g, x, y, z)
    }

    /// Applies the named rule alone to `node` (canonicalised first, as the constructors do).
    fn apply(g: &Graph, name: &str, node: Node) -> Option<Rewrite> {
        let r = rule(name).unwrap_or_else(|| panic!("no rule {name}"));
        (r.apply)(g, &g.canonical(node))
    }

    fn c(v: f64) -> Rewrite {
        Rewrite::Const(v)
    }

    #[test]
    fn rule_names_are_unique_and_tested() {
        let source = include_str!("rules.rs");
        for (i, r) in RULES.iter().enumerate() {
            assert!(
                RULES[..i].iter().all(|o| o.name != r.name),
                "duplicate {}",
                r.name
            );
            assert!(
                source.contains(&format!("fn {}() {{", r.name)),
                "rule {} has no unit test named after it",
                r.name
            );
        }
    }

    #[test]
    fn constant_fold() {
        let mut g = Graph::new(RULES);
        let a = g.constant(3.0);
        let b = g.constant(-4.0);
        let zero = g.constant(0.0);
        assert_eq!(apply(&g, "constant_fold", Node::Add(a, b)), Some(c(-1.0)));
        assert_eq!(apply(&g, "constant_fold", Node::Sub(a, b)), Some(c(7.0)));
        assert_eq!(apply(&g, "constant_fold", Node::Mul(a, b)), Some(c(-12.0)));
        assert_eq!(apply(&g, "constant_fold", Node::Div(a, b)), Some(c(-0.75)));
        assert_eq!(apply(&g, "constant_fold", Node::Neg(a)), Some(c(-3.0)));
        assert_eq!(
            apply(&g, "constant_fold", Node::Sqrt(a)),
            Some(c(3.0f64.sqrt()))
        );
        assert_eq!(
            apply(&g, "constant_fold", Node::Atan2(a, b)),
            Some(c(libm::atan2(3.0, -4.0)))
        );
        // Non-finite results are not folded.
        assert_eq!(apply(&g, "constant_fold", Node::Div(a, zero)), None);
        assert_eq!(apply(&g, "constant_fold", Node::Sqrt(b)), None);
        // Through the constructors: -(c) is the constant -c.
        let n = g.neg(a);
        assert_eq!(g.const_value(n), Some(-3.0));
        let x = g.input(0, 0);
        assert_eq!(apply(&g, "constant_fold", Node::Add(a, x)), None);
    }

    #[test]
    fn add_zero() {
        let (mut g, x, ..) = setup();
        let zero = g.constant(0.0);
        assert_eq!(apply(&g, "add_zero", Node::Add(x, zero)), Some(x.into()));
        assert_eq!(g.add(x, zero), x);
        assert_eq!(g.add(zero, x), x);
    }

    #[test]
    fn add_neg_const() {
        let (mut g, x, ..) = setup();
        let m = g.constant(-0.5);
        let half = g.constant(0.5);
        assert_eq!(
            apply(&g, "add_neg_const", Node::Add(x, m)),
            Some(sub(x, c(0.5)))
        );
        let s = g.add(x, m);
        assert_eq!(g.node(s), Node::Sub(x, half));
        assert_eq!(apply(&g, "add_neg_const", Node::Add(x, half)), None);
    }

    #[test]
    fn add_neg() {
        let (mut g, x, y, _) = setup();
        let ny = g.neg(y);
        assert_eq!(apply(&g, "add_neg", Node::Add(x, ny)), Some(sub(x, y)));
        assert_eq!(apply(&g, "add_neg", Node::Add(ny, x)), Some(sub(x, y)));
        let s = g.add(ny, x);
        assert_eq!(g.node(s), Node::Sub(x, y));
        // (-x) + (-y) = -(x + y): one addition and one negation instead of three operations.
        let nx = g.neg(x);
        let s = g.add(nx, ny);
        let xy = g.add(x, y);
        assert_eq!(g.node(s), Node::Neg(xy));
    }

    #[test]
    fn add_neg_const_mul() {
        let (mut g, x, y, _) = setup();
        let m = g.constant(-0.5);
        let mx = g.mul(m, x);
        assert_eq!(
            apply(&g, "add_neg_const_mul", Node::Add(y, mx)),
            Some(sub(y, mul(c(0.5), x)))
        );
        assert_eq!(
            apply(&g, "add_neg_const_mul", Node::Add(mx, y)),
            Some(sub(y, mul(c(0.5), x)))
        );
        let s = g.add(mx, y);
        let half = g.constant(0.5);
        let hx = g.mul(half, x);
        assert_eq!(g.node(s), Node::Sub(y, hx));
        // Two negative products: one keeps its sign, no operation is added.
        let m2 = g.constant(-2.0);
        let my = g.mul(m2, y);
        let s = g.add(mx, my);
        let two = g.constant(2.0);
        let ty = g.mul(two, y);
        assert_eq!(g.node(s), Node::Sub(mx, ty));
    }

    #[test]
    fn sub_neg_const_mul() {
        let (mut g, x, y, _) = setup();
        let m = g.constant(-0.5);
        let mx = g.mul(m, x);
        assert_eq!(
            apply(&g, "sub_neg_const_mul", Node::Sub(y, mx)),
            Some(add(y, mul(c(0.5), x)))
        );
        let s = g.sub(y, mx);
        let half = g.constant(0.5);
        let hx = g.mul(half, x);
        assert_eq!(g.node(s), Node::Add(y, hx));
        assert_eq!(apply(&g, "sub_neg_const_mul", Node::Sub(mx, y)), None);
    }

    #[test]
    fn sub_zero() {
        let (mut g, x, ..) = setup();
        let zero = g.constant(0.0);
        assert_eq!(apply(&g, "sub_zero", Node::Sub(x, zero)), Some(x.into()));
        assert_eq!(g.sub(x, zero), x);
    }

    #[test]
    fn zero_sub() {
        let (mut g, x, ..) = setup();
        let zero = g.constant(0.0);
        assert_eq!(apply(&g, "zero_sub", Node::Sub(zero, x)), Some(neg(x)));
        let n = g.sub(zero, x);
        assert_eq!(g.node(n), Node::Neg(x));
    }

    #[test]
    fn sub_self() {
        let (mut g, x, ..) = setup();
        assert_eq!(apply(&g, "sub_self", Node::Sub(x, x)), Some(c(0.0)));
        let d = g.sub(x, x);
        assert_eq!(g.const_value(d), Some(0.0));
    }

    #[test]
    fn sub_neg_const() {
        let (mut g, x, ..) = setup();
        let m = g.constant(-2.0);
        let two = g.constant(2.0);
        assert_eq!(
            apply(&g, "sub_neg_const", Node::Sub(x, m)),
            Some(add(c(2.0), x))
        );
        let s = g.sub(x, m);
        assert_eq!(g.node(s), Node::Add(two, x));
    }

    #[test]
    fn sub_neg_rhs() {
        let (mut g, x, y, _) = setup();
        let ny = g.neg(y);
        assert_eq!(apply(&g, "sub_neg_rhs", Node::Sub(x, ny)), Some(add(x, y)));
        let s = g.sub(x, ny);
        assert_eq!(g.node(s), Node::Add(x, y));
    }

    #[test]
    fn sub_neg_lhs() {
        let (mut g, x, y, _) = setup();
        let nx = g.neg(x);
        assert_eq!(
            apply(&g, "sub_neg_lhs", Node::Sub(nx, y)),
            Some(neg(add(x, y)))
        );
        let s = g.sub(nx, y);
        let xy = g.add(x, y);
        assert_eq!(g.node(s), Node::Neg(xy));
        // (-x) - (-y) = y - x.
        let ny = g.neg(y);
        let s = g.sub(nx, ny);
        assert_eq!(g.node(s), Node::Sub(y, x));
    }

    #[test]
    fn mul_zero() {
        let (mut g, x, ..) = setup();
        let zero = g.constant(0.0);
        assert_eq!(apply(&g, "mul_zero", Node::Mul(x, zero)), Some(c(0.0)));
        assert_eq!(g.mul(x, zero), zero);
        let mz = g.constant(-0.0);
        assert_eq!(g.mul(mz, x), zero);
    }

    #[test]
    fn mul_one() {
        let (mut g, x, ..) = setup();
        let one = g.constant(1.0);
        assert_eq!(apply(&g, "mul_one", Node::Mul(x, one)), Some(x.into()));
        assert_eq!(g.mul(x, one), x);
    }

    #[test]
    fn mul_minus_one() {
        let (mut g, x, ..) = setup();
        let m = g.constant(-1.0);
        assert_eq!(apply(&g, "mul_minus_one", Node::Mul(x, m)), Some(neg(x)));
        let p = g.mul(x, m);
        assert_eq!(g.node(p), Node::Neg(x));
    }

    #[test]
    fn mul_const_neg() {
        let (mut g, x, ..) = setup();
        let three = g.constant(3.0);
        let nx = g.neg(x);
        assert_eq!(
            apply(&g, "mul_const_neg", Node::Mul(nx, three)),
            Some(mul(c(-3.0), x))
        );
        let p = g.mul(nx, three);
        let m3 = g.constant(-3.0);
        assert_eq!(g.node(p), Node::Mul(m3, x));
    }

    #[test]
    fn mul_const_mul_const() {
        let (mut g, x, ..) = setup();
        let two = g.constant(2.0);
        let three = g.constant(3.0);
        let tx = g.mul(three, x);
        assert_eq!(
            apply(&g, "mul_const_mul_const", Node::Mul(two, tx)),
            Some(mul(c(6.0), x))
        );
        let p = g.mul(tx, two);
        let six = g.constant(6.0);
        assert_eq!(g.node(p), Node::Mul(six, x));
        // Not when the product of the constants would underflow.
        let tiny = g.constant(1e-200);
        let tx = g.mul(tiny, x);
        assert_eq!(apply(&g, "mul_const_mul_const", Node::Mul(tiny, tx)), None);
        // Not for products of two symbols.
        let y = g.input(1, 0);
        let xy = g.mul(x, y);
        assert_eq!(apply(&g, "mul_const_mul_const", Node::Mul(two, xy)), None);
    }

    #[test]
    fn mul_neg_neg() {
        let (mut g, x, y, _) = setup();
        let nx = g.neg(x);
        let ny = g.neg(y);
        assert_eq!(apply(&g, "mul_neg_neg", Node::Mul(nx, ny)), Some(mul(x, y)));
        let p = g.mul(nx, ny);
        assert_eq!(g.node(p), Node::Mul(x, y));
    }

    #[test]
    fn mul_neg() {
        let (mut g, x, y, _) = setup();
        let ny = g.neg(y);
        assert_eq!(apply(&g, "mul_neg", Node::Mul(x, ny)), Some(neg(mul(x, y))));
        assert_eq!(apply(&g, "mul_neg", Node::Mul(ny, x)), Some(neg(mul(x, y))));
        let p = g.mul(ny, x);
        let xy = g.mul(x, y);
        assert_eq!(g.node(p), Node::Neg(xy));
    }

    #[test]
    fn div_one() {
        let (mut g, x, ..) = setup();
        let one = g.constant(1.0);
        assert_eq!(apply(&g, "div_one", Node::Div(x, one)), Some(x.into()));
        assert_eq!(g.div(x, one), x);
    }

    #[test]
    fn div_minus_one() {
        let (mut g, x, ..) = setup();
        let m = g.constant(-1.0);
        assert_eq!(apply(&g, "div_minus_one", Node::Div(x, m)), Some(neg(x)));
        let q = g.div(x, m);
        assert_eq!(g.node(q), Node::Neg(x));
    }

    #[test]
    fn zero_div() {
        let (mut g, x, ..) = setup();
        let zero = g.constant(0.0);
        assert_eq!(apply(&g, "zero_div", Node::Div(zero, x)), Some(c(0.0)));
        assert_eq!(g.div(zero, x), zero);
    }

    #[test]
    fn div_self() {
        let (mut g, x, ..) = setup();
        assert_eq!(apply(&g, "div_self", Node::Div(x, x)), Some(c(1.0)));
        let q = g.div(x, x);
        assert_eq!(g.const_value(q), Some(1.0));
    }

    #[test]
    fn div_pow2() {
        let (mut g, x, ..) = setup();
        let four = g.constant(4.0);
        let mhalf = g.constant(-0.5);
        let three = g.constant(3.0);
        assert_eq!(
            apply(&g, "div_pow2", Node::Div(x, four)),
            Some(mul(c(0.25), x))
        );
        assert_eq!(
            apply(&g, "div_pow2", Node::Div(x, mhalf)),
            Some(mul(c(-2.0), x))
        );
        assert_eq!(apply(&g, "div_pow2", Node::Div(x, three)), None);
        let q = g.div(x, four);
        let quarter = g.constant(0.25);
        assert_eq!(g.node(q), Node::Mul(quarter, x));
        // The reciprocal of the largest power of two is subnormal: keep the division.
        let huge = g.constant(2f64.powi(1023));
        assert_eq!(apply(&g, "div_pow2", Node::Div(x, huge)), None);
    }

    #[test]
    fn div_neg_neg() {
        let (mut g, x, y, _) = setup();
        let nx = g.neg(x);
        let ny = g.neg(y);
        assert_eq!(apply(&g, "div_neg_neg", Node::Div(nx, ny)), Some(div(x, y)));
        let q = g.div(nx, ny);
        assert_eq!(g.node(q), Node::Div(x, y));
    }

    #[test]
    fn div_neg() {
        let (mut g, x, y, _) = setup();
        let nx = g.neg(x);
        let ny = g.neg(y);
        assert_eq!(apply(&g, "div_neg", Node::Div(nx, y)), Some(neg(div(x, y))));
        assert_eq!(apply(&g, "div_neg", Node::Div(x, ny)), Some(neg(div(x, y))));
        let q = g.div(nx, y);
        let xy = g.div(x, y);
        assert_eq!(g.node(q), Node::Neg(xy));
        // A constant numerator keeps its sign, so that 3 / y stays shared: 3 / (-y) = -(3 / y).
        let three = g.constant(3.0);
        let q = g.div(three, ny);
        let three_y = g.div(three, y);
        assert_eq!(g.node(q), Node::Neg(three_y));
    }

    #[test]
    fn neg_neg() {
        let (mut g, x, ..) = setup();
        let nx = g.neg(x);
        assert_eq!(apply(&g, "neg_neg", Node::Neg(nx)), Some(x.into()));
        assert_eq!(g.neg(nx), x);
    }

    #[test]
    fn neg_sub() {
        let (mut g, x, y, _) = setup();
        let d = g.sub(x, y);
        assert_eq!(apply(&g, "neg_sub", Node::Neg(d)), Some(sub(y, x)));
        let n = g.neg(d);
        assert_eq!(g.node(n), Node::Sub(y, x));
    }

    #[test]
    fn neg_const_add() {
        let (mut g, x, ..) = setup();
        let two = g.constant(2.0);
        let s = g.add(two, x);
        assert_eq!(
            apply(&g, "neg_const_add", Node::Neg(s)),
            Some(sub(c(-2.0), x))
        );
        let n = g.neg(s);
        let m2 = g.constant(-2.0);
        assert_eq!(g.node(n), Node::Sub(m2, x));
        let y = g.input(1, 0);
        let xy = g.add(x, y);
        assert_eq!(apply(&g, "neg_const_add", Node::Neg(xy)), None);
    }

    #[test]
    fn neg_const_mul() {
        let (mut g, x, ..) = setup();
        let two = g.constant(2.0);
        let p = g.mul(two, x);
        assert_eq!(
            apply(&g, "neg_const_mul", Node::Neg(p)),
            Some(mul(c(-2.0), x))
        );
        let n = g.neg(p);
        let m2 = g.constant(-2.0);
        assert_eq!(g.node(n), Node::Mul(m2, x));
    }

    #[test]
    fn neg_const_div() {
        let (mut g, x, ..) = setup();
        let three = g.constant(3.0);
        let q1 = g.div(three, x);
        let q2 = g.div(x, three);
        assert_eq!(apply(&g, "neg_const_div", Node::Neg(q1)), None);
        assert_eq!(
            apply(&g, "neg_const_div", Node::Neg(q2)),
            Some(div(x, c(-3.0)))
        );
        let n = g.neg(q2);
        let m3 = g.constant(-3.0);
        assert_eq!(g.node(n), Node::Div(x, m3));
    }

    /// The project's one seeded generator (`rand`'s StdRng), with the one draw this test needs.
    struct SeededRng(rand::rngs::StdRng);

    impl SeededRng {
        fn new(seed: u64) -> Self {
            use rand::SeedableRng;
            Self(rand::rngs::StdRng::seed_from_u64(seed))
        }
        fn below(&mut self, n: u64) -> u64 {
            use rand::RngExt;
            self.0.random_range(0..n)
        }
    }

    /// Builds random expressions both in the graph and directly in f64 and checks that
    /// simplification preserves the value (within a few ulps of the magnitudes involved).
    #[test]
    fn simplification_preserves_values_of_random_expressions() {
        let inputs = [0.7, -1.3, 2.5];
        let consts = [0.0, 1.0, -1.0, 2.0, -0.5, 0.25, 3.0];
        let mut rng = SeededRng::new(12345);
        for case in 0..300 {
            let mut g = Graph::new(RULES);
            // (node, direct value, magnitude bound for the error estimate)
            let mut pool: Vec<(NodeId, f64, f64)> = Vec::new();
            for (i, &v) in inputs.iter().enumerate() {
                pool.push((g.input(0, i as u16), v, v.abs()));
            }
            for _ in 0..12 {
                let pick = |rng: &mut SeededRng, pool: &Vec<(NodeId, f64, f64)>| {
                    pool[rng.below(pool.len() as u64) as usize]
                };
                let (a, va, ma) = pick(&mut rng, &pool);
                let (b, vb, mb) = if rng.below(4) == 0 {
                    let v = consts[rng.below(consts.len() as u64) as usize];
                    (g.constant(v), v, v.abs())
                } else {
                    pick(&mut rng, &pool)
                };
                let entry = match rng.below(6) {
                    0 => (g.add(a, b), va + vb, ma + mb),
                    1 => (g.sub(a, b), va - vb, ma + mb),
                    2 => (g.mul(a, b), va * vb, ma * mb),
                    3 => {
                        // Divide by 1 + b^2 so the divisor never vanishes.
                        let one = g.constant(1.0);
                        let bb = g.mul(b, b);
                        let d = g.add(one, bb);
                        (g.div(a, d), va / (1.0 + vb * vb), ma)
                    }
                    4 => (g.neg(a), -va, ma),
                    _ => {
                        let aa = g.mul(a, a);
                        (g.sqrt(aa), (va * va).sqrt(), ma)
                    }
                };
                pool.push(entry);
            }
            let values = g.eval(&[&inputs]);
            for &(id, direct, magnitude) in &pool {
                let err = (values[id.index()] - direct).abs();
                assert!(
                    err <= 1e-14 * (1.0 + magnitude),
                    "case {case}: node {id} = {:?}: graph {} vs direct {direct}",
                    g.node(id),
                    values[id.index()]
                );
            }
        }
    }
}
