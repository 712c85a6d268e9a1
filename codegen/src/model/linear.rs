//! Linear coefficients of expressions that are affine in some inputs, by forward-mode
//! differentiation over the graph.
//!
//! The right-hand side of the virtual-work equation is affine in the platform's angular
//! acceleration e (docs/model.md section 11), so its derivative with respect to `e_j` is
//! column j of the mass matrix, and contains no e at all. Differentiating through the smart
//! constructors of the graph keeps only the terms that depend on e: every derivative of an
//! e-independent node is an exact zero that is never built.

use crate::expr::graph::{Node, NodeId};
use crate::expr::sym::{Builder, Expr};

/// `coefficients[k][j]`: the derivative of `outputs[k]` with respect to the input node
/// `variables[j]`, for outputs that are affine in the variables (so the derivatives do not
/// depend on them).
///
/// # Panics
/// If a variable is not an input node, or an output is not affine in the variables (a
/// derivative still depends on one of them, or one reaches a `sqrt` or `atan2`): either is a
/// bug of the model.
pub fn linear_coefficients<'g>(
    b: &'g Builder,
    outputs: &[Expr<'g>],
    variables: &[Expr<'g>],
) -> Vec<Vec<Expr<'g>>> {
    for v in variables {
        assert!(
            matches!(v.node(), Node::Input { .. }),
            "linear_coefficients: {v:?} is not an input"
        );
    }
    // A snapshot: the derivatives are built into the same graph as we go.
    let (nodes, live) = {
        let g = b.graph();
        let live = g.live_nodes(outputs.iter().map(|o| o.id()));
        (g.nodes().to_vec(), live)
    };
    let columns: Vec<Vec<Expr<'g>>> = variables
        .iter()
        .map(|v| derivatives(b, &nodes, &live, v.id(), outputs))
        .collect();
    let roots: Vec<NodeId> = columns.iter().flatten().map(|d| d.id()).collect();
    let depends = b.graph().live_nodes(roots);
    for v in variables {
        assert!(
            !depends[v.id().index()],
            "linear_coefficients: the outputs are not affine in {v:?}"
        );
    }
    (0..outputs.len())
        .map(|k| columns.iter().map(|col| col[k]).collect())
        .collect()
}

/// d(output)/d(variable) for every output, by one forward sweep over the live nodes.
fn derivatives<'g>(
    b: &'g Builder,
    nodes: &[Node],
    live: &[bool],
    variable: NodeId,
    outputs: &[Expr<'g>],
) -> Vec<Expr<'g>> {
    // None is an exact zero.
    let mut d: Vec<Option<Expr<'g>>> = vec![None; nodes.len()];
    let sum = |x: Option<Expr<'g>>, y: Option<Expr<'g>>| match (x, y) {
        (Some(x), Some(y)) => Some(x + y),
        (x, None) => x,
        (None, y) => y,
    };
    for (i, node) in nodes.iter().enumerate() {
        if !live[i] {
            continue;
        }
        let e = |id: NodeId| b.expr(id);
        d[i] = match *node {
            Node::Const(_) => None,
            Node::Input { .. } => (i == variable.index()).then(|| b.one()),
            Node::Add(x, y) => sum(d[x.index()], d[y.index()]),
            Node::Sub(x, y) => sum(d[x.index()], d[y.index()].map(|dy| -dy)),
            Node::Neg(x) => d[x.index()].map(|dx| -dx),
            Node::Mul(x, y) => sum(
                d[x.index()].map(|dx| dx * e(y)),
                d[y.index()].map(|dy| e(x) * dy),
            ),
            Node::Div(x, y) => {
                assert!(
                    d[y.index()].is_none(),
                    "linear_coefficients: division by an expression of the variable"
                );
                d[x.index()].map(|dx| dx / e(y))
            }
            Node::Sqrt(x) | Node::Atan2(x, _) | Node::Atan2(_, x) if d[x.index()].is_some() => {
                panic!("linear_coefficients: sqrt or atan2 of an expression of the variable")
            }
            Node::Sqrt(_) | Node::Atan2(..) => None,
        };
    }
    outputs
        .iter()
        .map(|o| d[o.id().index()].unwrap_or_else(|| b.zero()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_of_an_affine_expression_are_exact() {
        let b = Builder::new();
        let [x, y] = b.inputs::<2>(0);
        let [e0, e1] = b.inputs::<2>(1);
        // f = (x e0 - 3 e1) / y + x^2 + sqrt(y), g = -(e1 x) - e0.
        let f = (x * e0 - 3.0 * e1) / y + x.square() + y.sqrt();
        let g = -(e1 * x) - e0;
        let c = linear_coefficients(&b, &[f, g], &[e0, e1]);
        let v = b.graph().eval(&[&[2.0, 4.0], &[10.0, 20.0]]);
        let at = |e: Expr<'_>| v[e.id().index()];
        assert_eq!(at(c[0][0]), 0.5);
        assert_eq!(at(c[0][1]), -0.75);
        assert_eq!(at(c[1][0]), -1.0);
        assert_eq!(at(c[1][1]), -2.0);
    }

    #[test]
    fn an_unused_variable_has_zero_coefficients() {
        let b = Builder::new();
        let [x, e0] = b.inputs::<2>(0);
        let c = linear_coefficients(&b, &[x * 2.0], &[e0]);
        assert_eq!(c[0][0].const_value(), Some(0.0));
    }

    #[test]
    #[should_panic(expected = "not affine")]
    fn a_product_of_two_variables_is_refused() {
        let b = Builder::new();
        let [e0, e1] = b.inputs::<2>(0);
        let _ = linear_coefficients(&b, &[e0 * e1], &[e0, e1]);
    }

    #[test]
    #[should_panic(expected = "sqrt or atan2")]
    fn a_square_root_of_a_variable_is_refused() {
        let b = Builder::new();
        let [e0] = b.inputs::<1>(0);
        let _ = linear_coefficients(&b, &[e0.sqrt()], &[e0]);
    }
}
