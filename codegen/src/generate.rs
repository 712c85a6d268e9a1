//! The generator's entry point: robot parameters in, formatted Rust source out (no IO).

use proc_macro2::TokenStream;
use quote::quote;

use crate::expr::atan2::Atan2;
use crate::expr::emit::{
    emit_function, emit_function_in, format_file, math_shims_in, retype, Arg, Function,
    MathBackend, OpCounts, Output, Precision,
};
use crate::expr::emit_batch::batch_modules;
use crate::expr::graph::Graph;
use crate::expr::sym::Mat3;
use crate::expr::sym::{Builder, Expr};
use crate::model::mass_matrix::mass_matrix;
use crate::model::tracker::{direct_kinematics_track, TRACK_STEPS};
use crate::model::velocity_map::velocity_map;
use crate::model::{inverse_dynamics, leg_angles, Inputs, Mechanism};
use crate::{DynamicModel, Leg, RobotParams};

/// How to generate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// Where `sqrt` and `atan2` come from.
    pub math: MathBackend,
    /// The floating-point type of every number (`f64` by default).
    pub precision: Precision,
    /// Which `atan2` the angles use: the branch-free polynomial by default
    /// (docs/model.md section 13).
    pub atan2: Atan2,
    /// Also emit the batch forms of every entry point (`*_batch` over several states at once,
    /// in the modules `batch`, `batch_sse2` and `batch_avx`; [`crate::expr::emit_batch`]).
    /// Off by default.
    pub batch: bool,
}

impl Default for Options {
    /// Code for a crate with `std`: `f64::sqrt` and the branch-free `atan2`.
    fn default() -> Self {
        Self {
            math: MathBackend::Std,
            precision: Precision::F64,
            atan2: Atan2::BranchFree,
            batch: false,
        }
    }
}

impl Options {
    /// Code for a `#![no_std]` crate with a `std` feature and a `libm` dependency, as
    /// `agile-wrist-generated`.
    pub fn no_std_crate() -> Self {
        Self {
            math: MathBackend::StdFeature,
            ..Self::default()
        }
    }

    /// The options of the checked-in sources of `agile-wrist-generated` in `precision`: a
    /// [`Options::no_std_crate`] with batch forms. One definition for the freshness test
    /// (`xtask`) and for the generator-only bootstrap (`examples/bootstrap_generated.rs`).
    pub fn generated_crate(precision: Precision) -> Self {
        Self {
            precision,
            batch: true,
            ..Self::no_std_crate()
        }
    }
}

/// One generated entry point: its name and operation counts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EntryPoint {
    /// Function name in the generated code.
    pub name: String,
    /// Operation counts of its body after simplification and dead-code elimination.
    pub ops: OpCounts,
}

/// The model's graph and the entry points over it: what every backend emits from.
#[derive(Clone, Debug)]
pub struct Model {
    /// The expression graph of every entry point.
    pub graph: Graph,
    /// The entry points, in the order of the generated file; their outputs are nodes of
    /// `graph`, their struct types those of [`output_types`].
    pub functions: Vec<Function>,
}

/// The model of `params` (graph and entry points), for backends other than [`generate`]
/// (the C backend, tests that evaluate the graph).
pub fn model_for(params: &RobotParams) -> Model {
    build_model(params)
}

fn arg_r() -> Arg {
    Arg {
        name: "r".into(),
        len: 9,
        doc: "platform orientation R = a_P0, row-major: `r[3 i + j] = R[i][j]`".into(),
    }
}

fn arg_w() -> Arg {
    Arg {
        name: "w".into(),
        len: 3,
        doc: "platform angular velocity, T0 components \\[rad/s\\]".into(),
    }
}

fn arg_e() -> Arg {
    Arg {
        name: "e".into(),
        len: 3,
        doc: "platform angular acceleration, T0 components \\[rad/s^2\\]".into(),
    }
}

fn arg_phi10() -> Arg {
    Arg {
        name: "phi10".into(),
        len: 3,
        doc: "actuated angles phi10 of legs A, B, C \\[rad\\], reduced to one turn exactly for a norm up to 1e8 (f64; see `phi10_range`), to be kept within 2 pi in f32".into(),
    }
}

fn arg_guess() -> Arg {
    Arg {
        name: "r_guess".into(),
        len: 9,
        doc: "guess of R = a_P0 (a rotation, e.g. the previous result), row-major: \
              `r_guess[3 i + j] = R[i][j]`"
            .into(),
    }
}

/// A 3x3 matrix as 9 numbers, row-major.
fn row_major(m: Mat3<'_>) -> Output {
    Output::Array(m.ids().iter().flatten().copied().collect())
}

fn ids(v: [Expr<'_>; 3]) -> Output {
    Output::Array(v.iter().map(|x| x.id()).collect())
}

fn field(name: &str, out: Output) -> (String, Output) {
    (name.to_string(), out)
}

/// Validity figures: reach margins, rho^2, det Z per leg and det K.
fn validity(mech: &Mechanism<'_>, det_k: Expr<'_>) -> Output {
    Output::Struct {
        type_name: "Validity".into(),
        fields: vec![
            field("reach", ids(mech.pos.map(|p| p.reach))),
            field("rho_sq", ids(mech.pos.map(|p| p.rho_sq))),
            field("det_z", ids(mech.pos.map(|p| p.det_z))),
            field("det_k", Output::Scalar(det_k.id())),
        ],
    }
}

fn build_model(params: &RobotParams) -> Model {
    let b = Builder::new();
    let inputs = Inputs::new(&b);
    let mut functions = Vec::new();

    // Inverse kinematics and kinematics share the mechanism.
    let mech = Mechanism::new(&b, params, &inputs);
    let angles = Leg::ALL.map(|leg| leg_angles(params, &inputs, leg, &mech.pos[leg.index()]));
    let angle = |k: usize| ids(angles.map(|a| a[k]));
    functions.push(Function {
        name: "inverse_kinematics".into(),
        doc: "Inverse kinematics (docs/model.md section 4): the nine joint angles \\[rad\\] in (-pi, pi], \
              with the reach margins rho^2 - D^2 and rho^2 of every leg."
            .into(),
        args: vec![arg_r()],
        return_type: "InverseKinematics".into(),
        output: Output::Struct {
            type_name: "InverseKinematics".into(),
            fields: vec![
                field("phi10", angle(0)),
                field("phi21", angle(1)),
                field("phi32", angle(2)),
                field("reach", ids(mech.pos.map(|p| p.reach))),
                field("rho_sq", ids(mech.pos.map(|p| p.rho_sq))),
            ],
        },
    });

    let (_, _, det_k) = mech.k_solve();
    let rate = |k: usize| ids(mech.rates.map(|r| r.omega[k]));
    let acc = |k: usize| ids(mech.rates.map(|r| r.epsilon[k]));
    functions.push(Function {
        name: "kinematics".into(),
        doc: "Inverse kinematics of positions, velocities and accelerations (docs/model.md sections 4-5): \
              angles \\[rad\\], rates \\[rad/s\\] and accelerations \\[rad/s^2\\] of all nine joints."
            .into(),
        args: vec![arg_r(), arg_w(), arg_e()],
        return_type: "Kinematics".into(),
        output: Output::Struct {
            type_name: "Kinematics".into(),
            fields: vec![
                field("phi10", angle(0)),
                field("phi21", angle(1)),
                field("phi32", angle(2)),
                field("omega10", rate(0)),
                field("omega21", rate(1)),
                field("omega32", rate(2)),
                field("epsilon10", acc(0)),
                field("epsilon21", acc(1)),
                field("epsilon32", acc(2)),
                field("validity", validity(&mech, det_k)),
            ],
        },
    });

    for (name, model, what) in [
        (
            "inverse_dynamics_complete",
            DynamicModel::Complete,
            "complete model (all seven bodies)",
        ),
        (
            "inverse_dynamics_simplified",
            DynamicModel::Simplified,
            "simplified model (distal links as point masses)",
        ),
    ] {
        let dynamics = inverse_dynamics(&b, params, &inputs, model);
        functions.push(Function {
            name: name.into(),
            doc: format!(
                "Inverse dynamics by virtual work (docs/model.md section 6), {what}: actuator torques \
                 \\[N m\\], powers \\[W\\] and rates \\[rad/s\\]."
            ),
            args: vec![arg_r(), arg_w(), arg_e()],
            return_type: "Dynamics".into(),
            output: Output::Struct {
                type_name: "Dynamics".into(),
                fields: vec![
                    field("tau", ids(dynamics.tau)),
                    field("power", ids(dynamics.power)),
                    field("omega10", ids(dynamics.omega10)),
                    field("validity", validity(&mech, dynamics.det_k)),
                ],
            },
        });
    }

    // The entry points of the closed loop (velocity map, mass matrix, direct kinematics),
    // built after the others so that the code of those is unchanged.
    let map = velocity_map(&mech);
    functions.push(Function {
        name: "jacobian".into(),
        doc: "The velocity map omega10 = K w (docs/model.md sections 5 and 11): K and K^-1 (row-major), \
              the singular values of K (largest first) and its inverse condition number \
              sigma_min / sigma_max, with the validity figures."
            .into(),
        args: vec![arg_r()],
        return_type: "VelocityMap".into(),
        output: Output::Struct {
            type_name: "VelocityMap".into(),
            fields: vec![
                field("k_matrix", row_major(map.k_matrix)),
                field("k_inverse", row_major(map.k_inverse)),
                field("singular_values", ids(map.singular_values)),
                field("inverse_condition", Output::Scalar(map.inverse_condition.id())),
                field("validity", validity(&mech, map.det_k)),
            ],
        },
    });

    for (name, model, what) in [
        (
            "mass_matrix_complete",
            DynamicModel::Complete,
            "complete model (all seven bodies)",
        ),
        (
            "mass_matrix_simplified",
            DynamicModel::Simplified,
            "simplified model (distal links as point masses)",
        ),
    ] {
        let mm = mass_matrix(&b, params, &inputs, model);
        functions.push(Function {
            name: name.into(),
            doc: format!(
                "The forward-dynamics form K^T tau = M e + h of the virtual-work equation \
                 (docs/model.md section 11), {what}: M \\[kg m^2\\] (all nine entries, row-major), \
                 h \\[N m\\] and K (row-major), with the validity figures."
            ),
            args: vec![arg_r(), arg_w()],
            return_type: "MassMatrix".into(),
            output: Output::Struct {
                type_name: "MassMatrix".into(),
                fields: vec![
                    field(
                        "m",
                        Output::Array(mm.m.iter().flatten().map(|x| x.id()).collect()),
                    ),
                    field("h", mm.h.to_output()),
                    field("k_matrix", row_major(mm.k_matrix)),
                    field("validity", validity(&mech, mm.det_k)),
                ],
            },
        });
    }

    let track = direct_kinematics_track(&b, params, TRACK_STEPS);
    functions.push(Function {
        name: "direct_kinematics_track".into(),
        doc: format!(
            "Direct kinematics by tracking (docs/model.md section 11): {TRACK_STEPS} Newton steps on the \
             closure equations z2_i . z3_i = cos(gamma) from the guess, on the rotation group. \
             Returns the final R (row-major), the closure residuals there, the Newton correction \
             -J^-1 f there (its orientation error to first order, \\[rad\\]), \
             det J = -det K det Z_A det Z_B det Z_C and the validity figure of the reduction \
             of phi10 to one turn (at most 1: exact)."
        ),
        args: vec![arg_phi10(), arg_guess()],
        return_type: "Tracking".into(),
        output: Output::Struct {
            type_name: "Tracking".into(),
            fields: vec![
                field("r", row_major(track.r)),
                field("residual", track.residual.to_output()),
                field("correction", track.correction.to_output()),
                field("det_j", Output::Scalar(track.det_j.id())),
                field("phi10_range", Output::Scalar(track.phi10_range.id())),
            ],
        },
    });
    Model {
        graph: b.into_graph(),
        functions,
    }
}

/// The output types of the generated functions, as Rust items with `f64` fields (other
/// precisions and backends derive theirs from these).
pub fn output_types() -> TokenStream {
    quote! {
        /// Figures from which a caller decides whether a result is valid (docs/model.md sections 4-5).
        #[repr(C)]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct Validity {
            /// Reach margin rho^2 - D^2 per leg: negative when the leg cannot reach.
            pub reach: [f64; 3],
            /// rho^2 per leg: zero when the platform axis lies on the actuator axis.
            pub rho_sq: [f64; 3],
            /// det Z per leg: zero in a serial (leg) singularity.
            pub det_z: [f64; 3],
            /// det K: zero in a parallel singularity.
            pub det_k: f64,
        }

        /// Joint angles \[rad\], legs A, B, C, and the reach figures of every leg.
        #[repr(C)]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct InverseKinematics {
            /// Actuated angles phi10 \[rad\].
            pub phi10: [f64; 3],
            /// Elbow angles phi21 \[rad\].
            pub phi21: [f64; 3],
            /// Platform joint angles phi32 \[rad\].
            pub phi32: [f64; 3],
            /// Reach margins rho^2 - D^2.
            pub reach: [f64; 3],
            /// rho^2.
            pub rho_sq: [f64; 3],
        }

        /// Angles \[rad\], rates \[rad/s\] and accelerations \[rad/s^2\] of all nine joints, legs A, B, C.
        #[repr(C)]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct Kinematics {
            /// phi10 \[rad\].
            pub phi10: [f64; 3],
            /// phi21 \[rad\].
            pub phi21: [f64; 3],
            /// phi32 \[rad\].
            pub phi32: [f64; 3],
            /// omega10 \[rad/s\].
            pub omega10: [f64; 3],
            /// omega21 \[rad/s\].
            pub omega21: [f64; 3],
            /// omega32 \[rad/s\].
            pub omega32: [f64; 3],
            /// epsilon10 \[rad/s^2\].
            pub epsilon10: [f64; 3],
            /// epsilon21 \[rad/s^2\].
            pub epsilon21: [f64; 3],
            /// epsilon32 \[rad/s^2\].
            pub epsilon32: [f64; 3],
            /// Validity figures.
            pub validity: Validity,
        }

        /// Actuator torques \[N m\], powers \[W\] and rates \[rad/s\], legs A, B, C.
        #[repr(C)]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct Dynamics {
            /// tau_i: torque of motor i on its proximal link about +z1 \[N m\].
            pub tau: [f64; 3],
            /// p_i = tau_i omega10_i \[W\].
            pub power: [f64; 3],
            /// omega10_i \[rad/s\].
            pub omega10: [f64; 3],
            /// Validity figures.
            pub validity: Validity,
        }

        /// The velocity map omega10 = K w at one orientation (docs/model.md sections 5 and 11).
        #[repr(C)]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct VelocityMap {
            /// K, row-major (`k_matrix[3 i + j] = K[i][j]`): row i is K_i = (z2 x z3)_i / det Z_i.
            pub k_matrix: [f64; 9],
            /// K^-1, row-major: maps actuator rates \[rad/s\] to w \[rad/s\] (T0 components).
            pub k_inverse: [f64; 9],
            /// Singular values of K, largest first.
            pub singular_values: [f64; 3],
            /// sigma_min / sigma_max: 1 at an isotropic pose, 0 at a parallel singularity
            /// (may exceed 1 by a rounding error).
            pub inverse_condition: f64,
            /// Validity figures (det K is the determinant of `k_matrix`).
            pub validity: Validity,
        }

        /// K^T tau = M e + h at one state (R, w) (docs/model.md section 11).
        #[repr(C)]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct MassMatrix {
            /// M \[kg m^2\], all nine entries, row-major (`m[3 i + j] = M[i][j]`), each
            /// computed on its own: symmetric up to rounding.
            pub m: [f64; 9],
            /// h \[N m\]: velocity-product and gravity terms, T0 components.
            pub h: [f64; 3],
            /// K, row-major.
            pub k_matrix: [f64; 9],
            /// Validity figures.
            pub validity: Validity,
        }

        /// The result of the direct-kinematics tracker: the final iterate and the figures
        /// from which a caller decides whether it converged (docs/model.md section 11).
        #[repr(C)]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct Tracking {
            /// R = a_P0 after the last step, row-major.
            pub r: [f64; 9],
            /// Closure residuals z2_i . z3_i - cos(gamma) at R, legs A, B, C.
            pub residual: [f64; 3],
            /// The Newton correction -J^-1 f at R \[rad\], T0 components: the orientation
            /// error of R to first order (the rotation-angle residual).
            pub correction: [f64; 3],
            /// det J = -det K det Z_A det Z_B det Z_C at R: zero in a parallel singularity.
            pub det_j: f64,
            /// |phi10|^2 / 1e16 (the squared norm of the actuated angles over the squared
            /// bound 1e8 rad): at most 1 when they are reduced to one turn exactly. Larger:
            /// the result is meaningless. (In f32 the angles are not reduced: keep them
            /// within 2 pi.)
            pub phi10_range: f64,
        }
    }
}

/// Operation counts of every entry point for `params`, in the order of the generated file.
pub fn entry_points(params: &RobotParams) -> Vec<EntryPoint> {
    let model = build_model(params);
    model
        .functions
        .iter()
        .map(|f| EntryPoint {
            name: f.name.clone(),
            ops: emit_function(&model.graph, f).1,
        })
        .collect()
}

/// Rust source of the straight-line functions for `params`: pure, deterministic, no IO.
///
/// The text starts with a `// @generated` line naming the generator version and the robot;
/// it is a module body (no inner attributes), so it can be `include!`d into a module.
pub fn generate(params: &RobotParams, options: &Options) -> String {
    let model = build_model(params);
    let types = retype(output_types(), options.precision);
    let emitted: Vec<(TokenStream, OpCounts)> = model
        .functions
        .iter()
        .map(|f| emit_function_in(&model.graph, f, options.precision))
        .collect();
    let total: OpCounts = emitted.iter().map(|(_, ops)| *ops).sum();
    let shims = math_shims_in(options.math, options.atan2, &total, options.precision);
    let bodies = emitted.iter().map(|(tokens, _)| tokens);
    let batch = if options.batch {
        batch_modules(&model.graph, &model.functions, options.precision, &total)
    } else {
        TokenStream::new()
    };
    let file = quote! {
        #types
        #(#bodies)*
        #batch
        #shims
    };
    // The tokens are built by this crate: failing to parse them is a generator bug.
    let text =
        format_file(file).unwrap_or_else(|err| panic!("generator produced invalid Rust: {err}"));
    let precision = match options.precision {
        Precision::F64 => "",
        Precision::F32 => " in f32",
    };
    let header = format!(
        "// @generated by agile-wrist-codegen {}{precision} from {}; do not edit.\n\
         // Rebuilt by `agile_wrist_codegen::generate` (from build.rs) or by\n\
         // `agile-wrist codegen --robot FILE.toml --out FILE.rs`; the checked-in example in\n\
         // agile-wrist-generated by `UPDATE_EXPECT=1 cargo test -p xtask --test freshness`.\n\n",
        env!("CARGO_PKG_VERSION"),
        params.name.escape_default()
    );
    header + &text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atan2_option_chooses_the_emitted_function() {
        let params = RobotParams::agile_wrist();
        let branch_free = generate(&params, &Options::default());
        assert!(branch_free.contains("pub fn atan2(y: f64, x: f64) -> f64 {"));
        assert!(!branch_free.contains("f64::atan2("));
        let platform = generate(
            &params,
            &Options {
                atan2: Atan2::Platform,
                ..Options::default()
            },
        );
        assert!(platform.contains("fn atan2(y: f64, x: f64) -> f64 {\n    f64::atan2(y, x)\n}"));
        assert!(!platform.contains("pub fn atan2"));
        // Only the shim differs: the entry points call `atan2` either way.
        let bodies = |text: &str| text[..text.find("fn sqrt").expect("shim")].to_string();
        assert!(bodies(&branch_free) == bodies(&platform));
    }
}
