//! The generator's entry point: robot parameters in, formatted Rust source out (no IO).

use proc_macro2::TokenStream;
use quote::quote;

use crate::expr::emit::{
    emit_function, emit_function_in, format_file, math_shims_in, retype, Arg, Function,
    MathBackend, OpCounts, Output, Precision,
};
use crate::expr::emit_batch::{batch_support, emit_batch_function};
use crate::expr::graph::Graph;
use crate::expr::sym::{Builder, Expr};
use crate::model::{inverse_dynamics, leg_angles, Inputs, Mechanism};
use crate::{DynamicModel, Leg, RobotParams};

/// How to generate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// Where `sqrt` and `atan2` come from.
    pub math: MathBackend,
    /// The floating-point type of every number (`f64` by default).
    pub precision: Precision,
    /// Also emit the batch forms of every entry point (`*_lanes`, `*_batch`, the `Lanes` and
    /// `Batch` traits; [`crate::expr::emit_batch`]). Off by default.
    pub batch: bool,
}

impl Default for Options {
    /// Code for a crate with `std`: `f64::sqrt`, `f64::atan2`.
    fn default() -> Self {
        Self {
            math: MathBackend::Std,
            precision: Precision::F64,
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
            precision: Precision::F64,
            batch: false,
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
    let mut total: OpCounts = emitted.iter().map(|(_, ops)| *ops).sum();
    let batch = if options.batch {
        // The batch support uses both shims (`impl Lanes for f64`, `lanes_atan2`).
        total.sqrt += 1;
        total.atan2 += 1;
        let support = batch_support(options.precision);
        let forms = model
            .functions
            .iter()
            .map(|f| emit_batch_function(&model.graph, f, options.precision));
        quote! {
            #support
            #(#forms)*
        }
    } else {
        TokenStream::new()
    };
    let shims = math_shims_in(options.math, &total, options.precision);
    let bodies = emitted.iter().map(|(tokens, _)| tokens);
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
