//! Symbolic first derivatives over the expression graph, in forward mode ([`directional`]) and
//! reverse mode ([`gradients`]).
//!
//! Both build the derivative expressions into the same graph as the expressions they
//! differentiate, through the smart constructors: a derivative reuses the primal's nodes
//! (`d sqrt(a) = da / (2 sqrt(a))` refers to the node `sqrt(a)` itself, `d (a / b)` to `a / b`),
//! and hash-consing shares whatever the derivatives have in common with the primal and with each
//! other. An exact zero derivative (of a constant, of an input that is not differentiated, of
//! every node that depends on neither) is `None` and is never built, so no derivative carries
//! a multiplication by zero or an addition of zero; where a product of two non-zero factors is
//! zero for a robot, the rules of [`super::rules`] fold it as they fold the primal.
//!
//! The rules, for `x` the node and `da`, `db` the derivatives of its operands:
//!
//! | node | derivative |
//! |---|---|
//! | constant | 0 |
//! | input | its seed (forward) |
//! | `a + b`, `a - b`, `-a` | `da + db`, `da - db`, `-da` |
//! | `a b` | `da b + a db` |
//! | `x = a / b` | `(da - x db) / b` |
//! | `x = sqrt(a)` | `da (1/2) / x` |
//! | `atan2(a, b)` | `(b da - a db) / (a^2 + b^2)` |
//!
//! Reverse mode propagates the adjoint `x_bar` of every node to its operands with the same
//! partial derivatives (`a_bar += x_bar b`, `b_bar -= x_bar x / b`, ...), one sweep per output,
//! and gives the derivatives with respect to every input at once: cheaper than forward mode when
//! there are fewer outputs than directions, as for the three torques against nine directions
//! of (theta, w, e).
//!
//! The derivative of `sqrt` at 0 is infinite and that of `a / b` at `b = 0` too: as for the
//! primal, the generated code then gives what IEEE arithmetic gives, and the callers' validity
//! figures decide.

use super::graph::{Node, NodeId};
use super::sym::{Builder, Expr};

/// A derivative that may be an exact zero (`None`).
type Tangent<'g> = Option<Expr<'g>>;

fn plus<'g>(x: Tangent<'g>, y: Tangent<'g>) -> Tangent<'g> {
    match (x, y) {
        (Some(x), Some(y)) => Some(x + y),
        (x, None) => x,
        (None, y) => y,
    }
}

fn minus<'g>(x: Tangent<'g>, y: Tangent<'g>) -> Tangent<'g> {
    match (x, y) {
        (Some(x), Some(y)) => Some(x - y),
        (x, None) => x,
        (None, y) => y.map(|y| -y),
    }
}

/// The nodes of the graph so far and which of them `outputs` depend on: a snapshot, since the
/// derivatives are built into the same graph as we go.
fn snapshot(b: &Builder, outputs: &[Expr<'_>]) -> (Vec<Node>, Vec<bool>) {
    let g = b.graph();
    let live = g.live_nodes(outputs.iter().map(|o| o.id()));
    (g.nodes().to_vec(), live)
}

/// The derivatives of `outputs` along one direction (forward mode): `seeds` gives, for some
/// input nodes, the derivative of that input along the direction (an expression, which may
/// depend on any node: the rotation of the platform seeds R with `-R [u_k]x`); every other
/// input has derivative zero.
///
/// Returns `d outputs[k]` for every k, the constant 0 where it is an exact zero.
///
/// # Panics
/// If a seeded node is not an input node: a bug of the caller.
pub fn directional<'g>(
    b: &'g Builder,
    outputs: &[Expr<'g>],
    seeds: &[(Expr<'g>, Expr<'g>)],
) -> Vec<Expr<'g>> {
    for (input, _) in seeds {
        assert!(
            matches!(input.node(), Node::Input { .. }),
            "directional: {input:?} is not an input"
        );
    }
    let (nodes, live) = snapshot(b, outputs);
    let mut d: Vec<Tangent<'g>> = vec![None; nodes.len()];
    for (i, node) in nodes.iter().enumerate() {
        if !live[i] {
            continue;
        }
        let e = |id: NodeId| b.expr(id);
        let this = b.expr(NodeId::from_index(i));
        d[i] = match *node {
            Node::Const(_) => None,
            Node::Input { .. } => seeds
                .iter()
                .find(|(input, _)| input.id().index() == i)
                .map(|&(_, seed)| seed),
            Node::Add(x, y) => plus(d[x.index()], d[y.index()]),
            Node::Sub(x, y) => minus(d[x.index()], d[y.index()]),
            Node::Neg(x) => d[x.index()].map(|dx| -dx),
            Node::Mul(x, y) => plus(
                d[x.index()].map(|dx| dx * e(y)),
                d[y.index()].map(|dy| e(x) * dy),
            ),
            Node::Div(x, y) => match (d[x.index()], d[y.index()]) {
                (None, None) => None,
                (Some(dx), None) => Some(dx / e(y)),
                (dx, Some(dy)) => minus(dx, Some(this * dy)).map(|n| n / e(y)),
            },
            Node::Sqrt(x) => d[x.index()].map(|dx| (dx * 0.5) / this),
            Node::Atan2(y, x) => {
                let (dy, dx) = (d[y.index()], d[x.index()]);
                minus(dy.map(|dy| e(x) * dy), dx.map(|dx| e(y) * dx))
                    .map(|n| n / (e(x).square() + e(y).square()))
            }
        };
    }
    outputs
        .iter()
        .map(|o| d[o.id().index()].unwrap_or_else(|| b.zero()))
        .collect()
}

/// The derivatives of every output with respect to every variable (reverse mode):
/// `result[k][j] = d outputs[k] / d variables[j]`, the constant 0 where it is an exact zero.
///
/// One backward sweep per output over the nodes it depends on, accumulating the adjoints in
/// the order of the sweep (deterministic: the arena order, last node first).
///
/// # Panics
/// If a variable is not an input node: a bug of the caller.
pub fn gradients<'g>(
    b: &'g Builder,
    outputs: &[Expr<'g>],
    variables: &[Expr<'g>],
) -> Vec<Vec<Expr<'g>>> {
    for v in variables {
        assert!(
            matches!(v.node(), Node::Input { .. }),
            "gradients: {v:?} is not an input"
        );
    }
    let (nodes, _) = snapshot(b, outputs);
    outputs
        .iter()
        .map(|output| {
            let adjoint = adjoints(b, &nodes, *output);
            variables
                .iter()
                .map(|v| adjoint[v.id().index()].unwrap_or_else(|| b.zero()))
                .collect()
        })
        .collect()
}

/// The adjoint `d output / d node` of every node of `nodes` (`None`: an exact zero).
fn adjoints<'g>(b: &'g Builder, nodes: &[Node], output: Expr<'g>) -> Vec<Tangent<'g>> {
    let mut bar: Vec<Tangent<'g>> = vec![None; nodes.len()];
    bar[output.id().index()] = Some(b.one());
    let e = |id: NodeId| b.expr(id);
    for i in (0..=output.id().index()).rev() {
        let Some(x_bar) = bar[i] else { continue };
        let this = b.expr(NodeId::from_index(i));
        let mut push = |to: NodeId, contribution: Expr<'g>| {
            bar[to.index()] = plus(bar[to.index()], Some(contribution));
        };
        match nodes[i] {
            Node::Const(_) | Node::Input { .. } => {}
            Node::Add(x, y) => {
                push(x, x_bar);
                push(y, x_bar);
            }
            Node::Sub(x, y) => {
                push(x, x_bar);
                push(y, -x_bar);
            }
            Node::Neg(x) => push(x, -x_bar),
            Node::Mul(x, y) => {
                push(x, x_bar * e(y));
                push(y, x_bar * e(x));
            }
            Node::Div(x, y) => {
                let over = x_bar / e(y);
                push(x, over);
                push(y, -(over * this));
            }
            Node::Sqrt(x) => push(x, (x_bar * 0.5) / this),
            Node::Atan2(y, x) => {
                let over = x_bar / (e(x).square() + e(y).square());
                push(y, over * e(x));
                push(x, -(over * e(y)));
            }
        }
    }
    bar
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A test function of two inputs.
    type Build = for<'a> fn(Expr<'a>, Expr<'a>) -> Expr<'a>;

    /// Central difference of `f` (built by `build` over inputs `x`, `y`) at `(x0, y0)` along
    /// `(dx, dy)`, extrapolated (Richardson: `(4 D(h/2) - D(h)) / 3`, error O(h^4)).
    fn finite_difference(build: Build, at: [f64; 2], along: [f64; 2]) -> f64 {
        let value = |t: f64| {
            let b = Builder::new();
            let [x, y] = b.inputs::<2>(0);
            let f = build(x, y);
            let p = [at[0] + t * along[0], at[1] + t * along[1]];
            let values = b.graph().eval(&[&p]);
            values[f.id().index()]
        };
        let central = |h: f64| (value(h) - value(-h)) / (2.0 * h);
        let h = 1e-3;
        (4.0 * central(h / 2.0) - central(h)) / 3.0
    }

    /// The forward and reverse derivatives of `build` at `at` along both inputs and along
    /// a mixed direction, against finite differences.
    fn check(name: &str, build: Build, at: [f64; 2]) {
        let b = Builder::new();
        let [x, y] = b.inputs::<2>(0);
        let f = build(x, y);
        let grad = gradients(&b, &[f], &[x, y]);
        let (sx, sy) = (b.constant(0.7), b.constant(-1.3));
        let mixed = directional(&b, &[f], &[(x, sx), (y, sy)])[0];
        let along_x = directional(&b, &[f], &[(x, b.one())])[0];
        let v = b.graph().eval(&[&at]);
        let value = |e: Expr<'_>| v[e.id().index()];
        let fd = |along| finite_difference(build, at, along);
        let close = |got: f64, want: f64, what: &str| {
            assert!(
                (got - want).abs() <= 1e-9 * (1.0 + want.abs()),
                "{name}: {what} {got} vs finite differences {want}"
            );
        };
        close(value(grad[0][0]), fd([1.0, 0.0]), "reverse d/dx");
        close(value(grad[0][1]), fd([0.0, 1.0]), "reverse d/dy");
        close(value(along_x), fd([1.0, 0.0]), "forward d/dx");
        close(value(mixed), fd([0.7, -1.3]), "forward mixed");
    }

    #[test]
    fn constants_have_zero_derivatives_that_are_never_built() {
        let b = Builder::new();
        let [x] = b.inputs::<1>(0);
        let c = b.constant(2.5);
        let before = b.graph().len();
        assert_eq!(gradients(&b, &[c], &[x])[0][0].const_value(), Some(0.0));
        assert_eq!(
            directional(&b, &[c], &[(x, b.one())])[0].const_value(),
            Some(0.0)
        );
        // Only the constants 0 and 1 themselves are new.
        assert!(b.graph().len() <= before + 2);
    }

    #[test]
    fn inputs_have_their_seed_or_zero() {
        let b = Builder::new();
        let [x, y] = b.inputs::<2>(0);
        let seed = y * 3.0;
        let d = directional(&b, &[x, y], &[(x, seed)]);
        assert_eq!(d[0].id(), seed.id());
        assert_eq!(d[1].const_value(), Some(0.0));
        let g = gradients(&b, &[x], &[x, y]);
        assert_eq!(g[0][0].const_value(), Some(1.0));
        assert_eq!(g[0][1].const_value(), Some(0.0));
    }

    #[test]
    fn add_is_differentiated() {
        check("add", |x, y| x + y * y, [0.3, -1.7]);
    }

    #[test]
    fn sub_is_differentiated() {
        check("sub", |x, y| x * x - y * x, [0.3, -1.7]);
    }

    #[test]
    fn mul_is_differentiated() {
        check("mul", |x, y| (x * y) * (x + 2.0), [0.9, 1.4]);
    }

    #[test]
    fn div_is_differentiated() {
        check("div", |x, y| (x * x + 1.0) / (y * x - 3.0), [0.6, -2.1]);
        check("div by a constant", |x, y| (x * y) / 7.0, [0.6, -2.1]);
        check("div of a constant", |x, y| 2.0 / (x + y), [0.6, 1.1]);
    }

    #[test]
    fn neg_is_differentiated() {
        check("neg", |x, y| -(x * y) + x, [0.6, -2.1]);
    }

    #[test]
    fn sqrt_is_differentiated() {
        check("sqrt", |x, y| (x * x + y * y * 3.0).sqrt(), [0.6, -2.1]);
    }

    #[test]
    fn atan2_is_differentiated() {
        check("atan2", |x, y| (y * x).atan2(x - 2.0 * y), [0.6, -2.1]);
        check("atan2 left half", |x, y| y.atan2(x), [-0.6, -2.1]);
    }

    #[test]
    fn derivatives_share_the_primal_nodes() {
        let b = Builder::new();
        let [x, y] = b.inputs::<2>(0);
        let s = (x * x + y).sqrt();
        let q = x / y;
        let before = b.graph().len();
        let d = directional(&b, &[s + q], &[(x, b.one())])[0];
        // d = x / s + 1 / y: the sqrt node is an operand, and no new square root is built.
        let g = b.graph();
        let live = g.live_nodes([d.id()]);
        assert!(
            live[s.id().index()],
            "the derivative of sqrt uses the sqrt node"
        );
        let new_sqrt = g
            .ids()
            .skip(before)
            .filter(|&id| matches!(g.node(id), Node::Sqrt(_)));
        assert_eq!(new_sqrt.count(), 0);
        let v = g.eval(&[&[0.8, 1.9]]);
        let want = 0.8 / (0.8f64 * 0.8 + 1.9).sqrt() + 1.0 / 1.9;
        assert!((v[d.id().index()] - want).abs() < 1e-15);
    }

    #[test]
    fn forward_and_reverse_agree_on_a_longer_chain() {
        let b = Builder::new();
        let [x, y, z] = b.inputs::<3>(0);
        let f = (x * y - z).sqrt() / (y + z * z) - (x / z).atan2(y);
        let g = gradients(&b, &[f], &[x, y, z]);
        let fw = [x, y, z].map(|v| directional(&b, &[f], &[(v, b.one())])[0]);
        let v = b.graph().eval(&[&[1.5, 2.0, 0.4]]);
        for j in 0..3 {
            let (r, f) = (v[g[0][j].id().index()], v[fw[j].id().index()]);
            assert!((r - f).abs() <= 1e-14 * f.abs().max(1.0), "{j}: {r} vs {f}");
        }
    }

    #[test]
    #[should_panic(expected = "is not an input")]
    fn a_seed_on_a_non_input_is_refused() {
        let b = Builder::new();
        let [x] = b.inputs::<1>(0);
        let y = x * 2.0;
        let _ = directional(&b, &[y], &[(y, b.one())]);
    }
}
