//! Symbolic values that read like math: [`Expr`] scalars, [`Vec3`] and [`Mat3`] over a shared
//! [`Builder`].
//!
//! Every operation goes through the smart constructors of [`Graph`], so the rules simplify as
//! the model is written: multiplying by a constant matrix with zero entries leaves no
//! multiplication by zero and no addition of zero in the graph.
//!
//! ```
//! use agile_wrist_codegen::expr::sym::{Builder, Mat3, Vec3};
//! use agile_wrist_codegen::expr::exact::rz;
//!
//! let b = Builder::new();
//! let [c, s] = b.inputs::<2>(0);
//! let m = Mat3::rz_cs(c, s) * rz(core::f64::consts::FRAC_PI_2);
//! let v = m * Vec3::from_const(&b, [0.0, 0.0, 2.0]);
//! assert_eq!(v.z().const_value(), Some(2.0));
//! ```
//!
//! Matrices are row-major (`m.get(row, col)`), like [`Matrix3`].

use std::cell::{Ref, RefCell};
use std::fmt;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use super::exact::{Matrix3, Vector3};
use super::graph::{Graph, Node, NodeId, TypeConstant};
use super::rules::RULES;

/// Owner of the graph that [`Expr`] values are built into, simplified by the rules of
/// [`RULES`].
pub struct Builder {
    graph: RefCell<Graph>,
}

impl Default for Builder {
    fn default() -> Self {
        Self {
            graph: RefCell::new(Graph::new(RULES)),
        }
    }
}

impl fmt::Debug for Builder {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Builder")
            .field("nodes", &self.graph.borrow().len())
            .finish()
    }
}

impl Builder {
    /// A builder over an empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// The constant `value`.
    ///
    /// # Panics
    /// If `value` is not finite (see [`Graph::constant`]).
    pub fn constant(&self, value: f64) -> Expr<'_> {
        let id = self.graph.borrow_mut().constant(value);
        self.expr(id)
    }

    /// The constant `kind`, whose value depends on the number type of the generated code
    /// ([`Graph::type_constant`]).
    pub fn type_constant(&self, kind: TypeConstant) -> Expr<'_> {
        let id = self.graph.borrow_mut().type_constant(kind);
        self.expr(id)
    }

    /// The constant `0`.
    pub fn zero(&self) -> Expr<'_> {
        self.constant(0.0)
    }

    /// The constant `1`.
    pub fn one(&self) -> Expr<'_> {
        self.constant(1.0)
    }

    /// Element `index` of function argument `arg`.
    pub fn input(&self, arg: u16, index: u16) -> Expr<'_> {
        let id = self.graph.borrow_mut().input(arg, index);
        self.expr(id)
    }

    /// Elements `0..N` of function argument `arg` (an argument `&[f64; N]`).
    ///
    /// # Panics
    /// If `N > u16::MAX + 1`.
    pub fn inputs<const N: usize>(&self, arg: u16) -> [Expr<'_>; N] {
        core::array::from_fn(|i| {
            let index = u16::try_from(i).expect("Builder::inputs: more than 65536 elements");
            self.input(arg, index)
        })
    }

    /// Wraps an existing node of this builder's graph.
    ///
    /// # Panics
    /// If `id` is not a node of the graph.
    pub fn expr(&self, id: NodeId) -> Expr<'_> {
        assert!(
            id.index() < self.graph.borrow().len(),
            "Builder::expr: {id} is not a node of this graph"
        );
        Expr { id, b: self }
    }

    /// Sum of the values, left to right (`0` for none).
    pub fn sum<'g>(&'g self, values: impl IntoIterator<Item = Expr<'g>>) -> Expr<'g> {
        values.into_iter().fold(self.zero(), |acc, v| acc + v)
    }

    /// Read access to the graph (do not hold it across operations on [`Expr`]s).
    pub fn graph(&self) -> Ref<'_, Graph> {
        self.graph.borrow()
    }

    /// The finished graph.
    pub fn into_graph(self) -> Graph {
        self.graph.into_inner()
    }

    fn unary(&self, a: NodeId, op: fn(&mut Graph, NodeId) -> NodeId) -> Expr<'_> {
        let id = op(&mut self.graph.borrow_mut(), a);
        Expr { id, b: self }
    }
}

/// A symbolic scalar: a node of a [`Builder`]'s graph.
#[derive(Clone, Copy)]
pub struct Expr<'g> {
    id: NodeId,
    b: &'g Builder,
}

impl fmt::Debug for Expr<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Expr({}: {:?})", self.id, self.b.graph().node(self.id))
    }
}

impl<'g> Expr<'g> {
    /// The node of the expression.
    pub fn id(self) -> NodeId {
        self.id
    }

    /// The builder the expression belongs to.
    pub fn builder(self) -> &'g Builder {
        self.b
    }

    /// The node itself.
    pub fn node(self) -> Node {
        self.b.graph().node(self.id)
    }

    /// The value if the expression is a constant.
    pub fn const_value(self) -> Option<f64> {
        self.b.graph().const_value(self.id)
    }

    /// True if the expression is the constant `value`.
    pub fn is_const(self, value: f64) -> bool {
        self.b.graph().is_const(self.id, value)
    }

    /// `sqrt(self)`.
    pub fn sqrt(self) -> Expr<'g> {
        self.b.unary(self.id, Graph::sqrt)
    }

    /// `atan2(self, x)`: the angle of the point `(x, self)`.
    pub fn atan2(self, x: Expr<'g>) -> Expr<'g> {
        self.binary(x, Graph::atan2)
    }

    /// `self * self`.
    pub fn square(self) -> Expr<'g> {
        self * self
    }

    /// A constant of the same builder.
    pub fn constant(self, value: f64) -> Expr<'g> {
        self.b.constant(value)
    }

    /// A constant of the same builder whose value depends on the number type
    /// ([`Builder::type_constant`]).
    pub fn type_constant(self, kind: TypeConstant) -> Expr<'g> {
        self.b.type_constant(kind)
    }

    fn binary(self, rhs: Expr<'g>, op: fn(&mut Graph, NodeId, NodeId) -> NodeId) -> Expr<'g> {
        assert!(
            std::ptr::eq(self.b, rhs.b),
            "Expr: operands belong to different Builders"
        );
        let id = op(&mut self.b.graph.borrow_mut(), self.id, rhs.id);
        Expr { id, b: self.b }
    }
}

macro_rules! scalar_binary_op {
    ($Trait:ident, $method:ident, $Assign:ident, $assign:ident, $graph_fn:path) => {
        impl<'g> $Trait for Expr<'g> {
            type Output = Expr<'g>;
            fn $method(self, rhs: Expr<'g>) -> Expr<'g> {
                self.binary(rhs, $graph_fn)
            }
        }

        impl<'g> $Trait<f64> for Expr<'g> {
            type Output = Expr<'g>;
            fn $method(self, rhs: f64) -> Expr<'g> {
                let rhs = self.b.constant(rhs);
                self.binary(rhs, $graph_fn)
            }
        }

        impl<'g> $Trait<Expr<'g>> for f64 {
            type Output = Expr<'g>;
            fn $method(self, rhs: Expr<'g>) -> Expr<'g> {
                rhs.b.constant(self).binary(rhs, $graph_fn)
            }
        }

        impl<'g> $Assign for Expr<'g> {
            fn $assign(&mut self, rhs: Expr<'g>) {
                *self = self.binary(rhs, $graph_fn);
            }
        }

        impl $Assign<f64> for Expr<'_> {
            fn $assign(&mut self, rhs: f64) {
                let rhs = self.b.constant(rhs);
                *self = self.binary(rhs, $graph_fn);
            }
        }
    };
}

scalar_binary_op!(Add, add, AddAssign, add_assign, Graph::add);
scalar_binary_op!(Sub, sub, SubAssign, sub_assign, Graph::sub);
scalar_binary_op!(Mul, mul, MulAssign, mul_assign, Graph::mul);
scalar_binary_op!(Div, div, DivAssign, div_assign, Graph::div);

impl<'g> Neg for Expr<'g> {
    type Output = Expr<'g>;
    fn neg(self) -> Expr<'g> {
        self.b.unary(self.id, Graph::neg)
    }
}

/// A symbolic 3-vector.
#[derive(Clone, Copy, Debug)]
pub struct Vec3<'g>([Expr<'g>; 3]);

impl<'g> Vec3<'g> {
    /// The vector `(x, y, z)`.
    pub fn new(x: Expr<'g>, y: Expr<'g>, z: Expr<'g>) -> Self {
        Vec3([x, y, z])
    }

    /// A constant vector.
    pub fn from_const(b: &'g Builder, v: Vector3) -> Self {
        Vec3(v.map(|x| b.constant(x)))
    }

    /// The vector of three expressions.
    pub fn from_array(v: [Expr<'g>; 3]) -> Self {
        Vec3(v)
    }

    /// The zero vector.
    pub fn zero(b: &'g Builder) -> Self {
        Vec3::from_const(b, [0.0; 3])
    }

    /// First component.
    pub fn x(self) -> Expr<'g> {
        self.0[0]
    }

    /// Second component.
    pub fn y(self) -> Expr<'g> {
        self.0[1]
    }

    /// Third component.
    pub fn z(self) -> Expr<'g> {
        self.0[2]
    }

    /// Component `i` (0, 1 or 2).
    pub fn get(self, i: usize) -> Expr<'g> {
        self.0[i]
    }

    /// The components.
    pub fn to_array(self) -> [Expr<'g>; 3] {
        self.0
    }

    /// The node ids of the components.
    pub fn ids(self) -> [NodeId; 3] {
        self.0.map(Expr::id)
    }

    /// The components as constants, if all are.
    pub fn const_value(self) -> Option<Vector3> {
        Some([
            self.0[0].const_value()?,
            self.0[1].const_value()?,
            self.0[2].const_value()?,
        ])
    }

    /// `self * k` for a symbolic scalar `k`.
    pub fn scale(self, k: Expr<'g>) -> Self {
        Vec3(self.0.map(|x| x * k))
    }

    /// Dot product `(x1 x2 + y1 y2) + z1 z2`.
    pub fn dot(self, o: Vec3<'g>) -> Expr<'g> {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }

    /// Dot product with a constant vector.
    pub fn dot_const(self, o: Vector3) -> Expr<'g> {
        self.0[0] * o[0] + self.0[1] * o[1] + self.0[2] * o[2]
    }

    /// Cross product `self x o`.
    pub fn cross(self, o: Vec3<'g>) -> Self {
        let [a1, a2, a3] = self.0;
        let [b1, b2, b3] = o.0;
        Vec3([a2 * b3 - a3 * b2, a3 * b1 - a1 * b3, a1 * b2 - a2 * b1])
    }

    /// `|self|^2 = self . self`.
    pub fn norm_squared(self) -> Expr<'g> {
        self.dot(self)
    }

    /// Applies `f` to every component.
    pub fn map(self, f: impl FnMut(Expr<'g>) -> Expr<'g>) -> Self {
        Vec3(self.0.map(f))
    }
}

impl<'g> Add for Vec3<'g> {
    type Output = Vec3<'g>;
    fn add(self, o: Vec3<'g>) -> Vec3<'g> {
        Vec3([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
}

impl<'g> Sub for Vec3<'g> {
    type Output = Vec3<'g>;
    fn sub(self, o: Vec3<'g>) -> Vec3<'g> {
        Vec3([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
}

impl<'g> AddAssign for Vec3<'g> {
    fn add_assign(&mut self, o: Vec3<'g>) {
        *self = *self + o;
    }
}

impl<'g> SubAssign for Vec3<'g> {
    fn sub_assign(&mut self, o: Vec3<'g>) {
        *self = *self - o;
    }
}

impl<'g> Neg for Vec3<'g> {
    type Output = Vec3<'g>;
    fn neg(self) -> Vec3<'g> {
        self.map(|x| -x)
    }
}

impl<'g> Mul<Expr<'g>> for Vec3<'g> {
    type Output = Vec3<'g>;
    fn mul(self, k: Expr<'g>) -> Vec3<'g> {
        self.scale(k)
    }
}

impl<'g> Mul<Vec3<'g>> for Expr<'g> {
    type Output = Vec3<'g>;
    fn mul(self, v: Vec3<'g>) -> Vec3<'g> {
        v.map(|x| self * x)
    }
}

impl<'g> Mul<f64> for Vec3<'g> {
    type Output = Vec3<'g>;
    fn mul(self, k: f64) -> Vec3<'g> {
        self.map(|x| x * k)
    }
}

impl<'g> Mul<Vec3<'g>> for f64 {
    type Output = Vec3<'g>;
    fn mul(self, v: Vec3<'g>) -> Vec3<'g> {
        v.map(|x| self * x)
    }
}

/// A symbolic 3x3 matrix, row-major: `get(row, col)`.
#[derive(Clone, Copy, Debug)]
pub struct Mat3<'g>([[Expr<'g>; 3]; 3]);

impl<'g> Mat3<'g> {
    /// The matrix with rows `r0`, `r1`, `r2`.
    pub fn from_rows(rows: [Vec3<'g>; 3]) -> Self {
        Mat3(rows.map(Vec3::to_array))
    }

    /// The matrix of expressions `m[row][col]`.
    pub fn from_array(m: [[Expr<'g>; 3]; 3]) -> Self {
        Mat3(m)
    }

    /// A constant matrix (row-major).
    pub fn from_const(b: &'g Builder, m: Matrix3) -> Self {
        Mat3(m.map(|row| row.map(|x| b.constant(x))))
    }

    /// The identity.
    pub fn identity(b: &'g Builder) -> Self {
        Mat3::from_const(b, super::exact::identity())
    }

    /// Passive rotation about x from a cosine and a sine:
    /// `[[1, 0, 0], [0, c, s], [0, -s, c]]`.
    pub fn rx_cs(c: Expr<'g>, s: Expr<'g>) -> Self {
        let (zero, one) = (c.constant(0.0), c.constant(1.0));
        Mat3([[one, zero, zero], [zero, c, s], [zero, -s, c]])
    }

    /// Passive rotation about y from a cosine and a sine:
    /// `[[c, 0, -s], [0, 1, 0], [s, 0, c]]`.
    pub fn ry_cs(c: Expr<'g>, s: Expr<'g>) -> Self {
        let (zero, one) = (c.constant(0.0), c.constant(1.0));
        Mat3([[c, zero, -s], [zero, one, zero], [s, zero, c]])
    }

    /// Passive rotation about z from a cosine and a sine:
    /// `[[c, s, 0], [-s, c, 0], [0, 0, 1]]`.
    pub fn rz_cs(c: Expr<'g>, s: Expr<'g>) -> Self {
        let (zero, one) = (c.constant(0.0), c.constant(1.0));
        Mat3([[c, s, zero], [-s, c, zero], [zero, zero, one]])
    }

    /// The skew matrix `~v` with `~v w = v x w`.
    pub fn skew(v: Vec3<'g>) -> Self {
        let [x, y, z] = v.0;
        let zero = x.constant(0.0);
        Mat3([[zero, -z, y], [z, zero, -x], [-y, x, zero]])
    }

    /// Entry at `row`, `col` (0-based).
    pub fn get(self, row: usize, col: usize) -> Expr<'g> {
        self.0[row][col]
    }

    /// Row `i` (0-based).
    pub fn row(self, i: usize) -> Vec3<'g> {
        Vec3(self.0[i])
    }

    /// Column `j` (0-based).
    pub fn col(self, j: usize) -> Vec3<'g> {
        Vec3([self.0[0][j], self.0[1][j], self.0[2][j]])
    }

    /// The entries, row-major.
    pub fn to_array(self) -> [[Expr<'g>; 3]; 3] {
        self.0
    }

    /// The node ids of the entries, row-major.
    pub fn ids(self) -> [[NodeId; 3]; 3] {
        self.0.map(|row| row.map(Expr::id))
    }

    /// The entries as constants, if all are.
    pub fn const_value(self) -> Option<Matrix3> {
        Some([
            self.row(0).const_value()?,
            self.row(1).const_value()?,
            self.row(2).const_value()?,
        ])
    }

    /// Transpose.
    pub fn transpose(self) -> Self {
        Mat3::from_rows([self.col(0), self.col(1), self.col(2)])
    }

    /// Determinant `row0 . (row1 x row2)`.
    pub fn det(self) -> Expr<'g> {
        self.row(0).dot(self.row(1).cross(self.row(2)))
    }

    /// `self * k` for a symbolic scalar `k`.
    pub fn scale(self, k: Expr<'g>) -> Self {
        self.map(|x| x * k)
    }

    /// Applies `f` to every entry.
    pub fn map(self, mut f: impl FnMut(Expr<'g>) -> Expr<'g>) -> Self {
        Mat3(self.0.map(|row| row.map(&mut f)))
    }
}

impl<'g> Mul for Mat3<'g> {
    type Output = Mat3<'g>;
    fn mul(self, o: Mat3<'g>) -> Mat3<'g> {
        let cols = [o.col(0), o.col(1), o.col(2)];
        Mat3(self.0.map(|row| cols.map(|c| Vec3(row).dot(c))))
    }
}

impl<'g> Mul<Vec3<'g>> for Mat3<'g> {
    type Output = Vec3<'g>;
    fn mul(self, v: Vec3<'g>) -> Vec3<'g> {
        Vec3(self.0.map(|row| Vec3(row).dot(v)))
    }
}

impl<'g> Mul<Vector3> for Mat3<'g> {
    type Output = Vec3<'g>;
    fn mul(self, v: Vector3) -> Vec3<'g> {
        Vec3(self.0.map(|row| Vec3(row).dot_const(v)))
    }
}

impl<'g> Mul<Matrix3> for Mat3<'g> {
    type Output = Mat3<'g>;
    fn mul(self, o: Matrix3) -> Mat3<'g> {
        let b = self.0[0][0].b;
        self * Mat3::from_const(b, o)
    }
}

impl<'g> Mul<Mat3<'g>> for Matrix3 {
    type Output = Mat3<'g>;
    fn mul(self, o: Mat3<'g>) -> Mat3<'g> {
        let b = o.0[0][0].b;
        Mat3::from_const(b, self) * o
    }
}

impl<'g> Mul<Vec3<'g>> for Matrix3 {
    type Output = Vec3<'g>;
    fn mul(self, v: Vec3<'g>) -> Vec3<'g> {
        Vec3(self.map(|row| v.dot_const(row)))
    }
}

impl<'g> Mul<Expr<'g>> for Mat3<'g> {
    type Output = Mat3<'g>;
    fn mul(self, k: Expr<'g>) -> Mat3<'g> {
        self.scale(k)
    }
}

impl<'g> Mul<f64> for Mat3<'g> {
    type Output = Mat3<'g>;
    fn mul(self, k: f64) -> Mat3<'g> {
        self.map(|x| x * k)
    }
}

impl<'g> Add for Mat3<'g> {
    type Output = Mat3<'g>;
    fn add(self, o: Mat3<'g>) -> Mat3<'g> {
        Mat3::from_rows([0, 1, 2].map(|i| self.row(i) + o.row(i)))
    }
}

impl<'g> Sub for Mat3<'g> {
    type Output = Mat3<'g>;
    fn sub(self, o: Mat3<'g>) -> Mat3<'g> {
        Mat3::from_rows([0, 1, 2].map(|i| self.row(i) - o.row(i)))
    }
}

impl<'g> Neg for Mat3<'g> {
    type Output = Mat3<'g>;
    fn neg(self) -> Mat3<'g> {
        self.map(|x| -x)
    }
}

#[cfg(test)]
mod tests {
    use super::super::exact::{mat_vec, matmul, ry, rz};
    use super::*;
    use crate::ir::{count_ops, Output};
    use core::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn operators_build_the_expected_nodes() {
        let b = Builder::new();
        let [x, y] = b.inputs::<2>(0);
        let e = (x + y) * 2.0 - 1.0 / x;
        let g = b.graph();
        let v = g.eval(&[&[4.0, 2.0]]);
        assert_eq!(v[e.id().index()], 12.0 - 0.25);
        drop(g);
        assert_eq!((x + 0.0).id(), x.id());
        assert_eq!((x * 1.0).id(), x.id());
        assert_eq!((-(-x)).id(), x.id());
        assert_eq!((x + y).id(), (y + x).id());
        assert_eq!((2.0 * x).id(), (x * 2.0).id());
        assert_eq!(x.square().id(), (x * x).id());
        assert_eq!(b.constant(3.0).sqrt().const_value(), Some(3f64.sqrt()));
        let mut acc = x;
        acc += y;
        acc *= 3.0;
        acc -= x;
        acc /= 2.0;
        let v = b.graph().eval(&[&[4.0, 2.0]]);
        assert_eq!(v[acc.id().index()], (3.0 * 6.0 - 4.0) / 2.0);
    }

    #[test]
    fn atan2_and_sqrt_evaluate_like_std() {
        let b = Builder::new();
        let [y, x] = b.inputs::<2>(0);
        let a = y.atan2(x);
        let r = (x.square() + y.square()).sqrt();
        let v = b.graph().eval(&[&[-1.0, -3.0]]);
        assert_eq!(v[a.id().index()], (-1.0f64).atan2(-3.0));
        assert_eq!(v[r.id().index()], 10f64.sqrt());
    }

    #[test]
    fn vector_algebra_agrees_with_constants() {
        let b = Builder::new();
        let u = Vec3::from_const(&b, [1.0, 2.0, 3.0]);
        let w = Vec3::from_const(&b, [-2.0, 0.5, 4.0]);
        assert_eq!(u.dot(w).const_value(), Some(11.0));
        assert_eq!(u.cross(w).const_value(), Some([6.5, -10.0, 4.5]));
        assert_eq!((u + w).const_value(), Some([-1.0, 2.5, 7.0]));
        assert_eq!((u - w).const_value(), Some([3.0, 1.5, -1.0]));
        assert_eq!((-u).const_value(), Some([-1.0, -2.0, -3.0]));
        assert_eq!((u * 2.0).const_value(), Some([2.0, 4.0, 6.0]));
        assert_eq!(
            u.scale(b.constant(0.5)).const_value(),
            Some([0.5, 1.0, 1.5])
        );
        assert_eq!(u.norm_squared().const_value(), Some(14.0));
        let m = Mat3::skew(u) * w;
        assert_eq!(m.const_value(), u.cross(w).const_value());
    }

    #[test]
    fn constant_matrix_products_match_the_f64_helpers() {
        let b = Builder::new();
        let a = rz(2.0 * PI / 3.0);
        let c = ry(0.4);
        let p = Mat3::from_const(&b, a) * Mat3::from_const(&b, c);
        assert_eq!(p.const_value(), Some(matmul(&a, &c)));
        let v = [0.3, -0.2, 0.9];
        assert_eq!(
            (Mat3::from_const(&b, a) * v).const_value(),
            Some(mat_vec(&a, &v))
        );
        assert_eq!(
            Mat3::from_const(&b, a).transpose().const_value(),
            Some(super::super::exact::transpose(&a))
        );
        assert_eq!(
            Mat3::from_const(&b, a)
                .det()
                .const_value()
                .map(|d| (d - 1.0).abs() < 1e-15),
            Some(true)
        );
    }

    #[test]
    fn zero_constants_vanish_in_products_with_symbolic_matrices() {
        let b = Builder::new();
        let [c, s] = b.inputs::<2>(0);
        // rz(pi/2) is [[0, 1, 0], [-1, 0, 0], [0, 0, 1]]: a pure permutation with a sign.
        let m = rz(FRAC_PI_2) * Mat3::rz_cs(c, s);
        let out = Output::from(m);
        let counts = count_ops(&b.graph(), &out);
        // Row 0 is (-s, c, 0), row 1 is (-c, -s, 0): two live negations, nothing else.
        assert_eq!(counts.add_sub + counts.mul + counts.div, 0, "{counts}");
        assert_eq!(counts.neg, 2, "{counts}");
        assert_eq!(m.get(0, 1).id(), c.id());
        assert_eq!(m.get(2, 2).const_value(), Some(1.0));
        let g = b.graph();
        for node in g.nodes() {
            if let Node::Mul(a, _) | Node::Add(a, _) = node {
                assert!(g.const_value(*a) != Some(0.0), "{node:?}");
            }
        }
    }

    #[test]
    fn rotation_products_push_negations_into_subtractions() {
        let b = Builder::new();
        let [c1, s1, c2, s2] = b.inputs::<4>(0);
        let m = Mat3::rz_cs(c1, s1) * Mat3::rz_cs(c2, s2);
        // m = [[c1 c2 - s1 s2, c1 s2 + s1 c2, 0], [-(c1 s2 + s1 c2), c1 c2 - s1 s2, 0], ...]:
        // the negations of rz_cs are absorbed into a subtraction or pushed out of a sum, and
        // hash-consing shares the repeated entries.
        let counts = count_ops(&b.graph(), &Output::from(m));
        assert_eq!(counts.mul, 4, "{counts}");
        assert_eq!(counts.add_sub, 2, "{counts}");
        assert_eq!(counts.neg, 1, "{counts}");
        assert_eq!(m.get(0, 0).id(), m.get(1, 1).id());
        assert_eq!((-m.get(0, 1)).id(), m.get(1, 0).id());
        // And the values are right.
        let (t1, t2) = (0.3f64, -1.1f64);
        let args = [t1.cos(), t1.sin(), t2.cos(), t2.sin()];
        let v = b.graph().eval(&[&args]);
        let expected = matmul(&rz(t1), &rz(t2));
        for i in 0..3 {
            for j in 0..3 {
                let got = v[m.get(i, j).id().index()];
                assert!((got - expected[i][j]).abs() < 1e-15, "({i}, {j}): {got}");
            }
        }
    }

    #[test]
    fn rotation_builders_follow_the_passive_convention() {
        let b = Builder::new();
        let t = 0.7f64;
        let (c, s) = (b.constant(t.cos()), b.constant(t.sin()));
        assert_eq!(
            Mat3::rx_cs(c, s).const_value(),
            Some(super::super::exact::rx(t))
        );
        assert_eq!(Mat3::ry_cs(c, s).const_value(), Some(ry(t)));
        assert_eq!(Mat3::rz_cs(c, s).const_value(), Some(rz(t)));
    }

    #[test]
    #[should_panic(expected = "different Builders")]
    fn mixing_builders_panics() {
        let b1 = Builder::new();
        let b2 = Builder::new();
        let _ = b1.input(0, 0) + b2.input(0, 0);
    }
}
