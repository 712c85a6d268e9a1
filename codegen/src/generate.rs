//! The generator's entry point: robot parameters in, formatted Rust source out (no IO).

use proc_macro2::TokenStream;
use quote::quote;

use crate::base::{base_parameters, BaseParameters, RegressorNodes};
use crate::emit::lanes::batch_modules;
use crate::emit::manifest::{manifest, standalone_manifest};
use crate::emit::rust::{emit_function, format_file, struct_items};
use crate::emit::shims::shims;
use crate::expr::graph::{Graph, NodeId};
use crate::expr::sym::{Builder, Expr};
use crate::expr::sym::{Mat3, Vec3};
use crate::ir::{
    Arg, Atan2, Auxiliaries, Function, IrError, MathBackend, OpCounts, Output, Precision, Schedule,
    Schema,
};
use crate::model::derivatives::inverse_dynamics_derivatives;
use crate::model::mass_matrix::mass_matrix;
use crate::model::regressor::regressor;
use crate::model::tracker::{direct_kinematics_track, TRACK_STEPS};
use crate::model::velocity_map::velocity_map;
use crate::model::{inverse_dynamics, leg_angles, Inputs, Mechanism};
use crate::outputs::OUTPUT_SCHEMA;
use crate::validate::checked;
use crate::{DynamicModel, Leg, ParamsError, RobotParams};
use agile_wrist_params::standard::{standard_parameters, STANDARD_PARAMETER_COUNT};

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
    /// in the modules `batch`, `batch_sse2` and `batch_avx`; [`crate::emit::lanes`]).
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
    /// [`Options::no_std_crate`] with batch forms. One definition for `cargo xtask regenerate`,
    /// the freshness test and the census of the shipped sources.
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
    /// `graph`, their struct types those of [`Model::schema`].
    pub functions: Vec<Function>,
    /// The output structs: [`OUTPUT_SCHEMA`] with the lengths that depend on the robot (the
    /// base regressor's) resolved.
    pub schema: Schema,
    /// The base parameters of the regressor (docs/model.md section 6, "Base parameters").
    pub base: BaseParameters,
}

/// The model of `params` (graph and entry points), for backends other than [`generate`]
/// (the C backend, tests that evaluate the graph).
///
/// # Errors
/// The error of [`RobotParams::validate`] (naming the field) when `params` is not valid.
pub fn model_for(params: &RobotParams) -> Result<Model, ParamsError> {
    Ok(build_model(checked(params)?))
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

/// The struct `name` of [`OUTPUT_SCHEMA`] with `values` for its fields, in order.
fn result_struct(name: &str, values: Vec<Output>) -> (String, Output) {
    (name.to_owned(), OUTPUT_SCHEMA.value(name, values))
}

/// An entry point returning the struct of `output` (from [`result_struct`]).
fn entry_point(name: &str, doc: String, args: Vec<Arg>, output: (String, Output)) -> Function {
    let (return_type, output) = output;
    Function {
        name: name.to_owned(),
        doc,
        args,
        return_type,
        output,
    }
}

/// A 3x3 matrix as 9 numbers, row-major.
fn row_major(m: Mat3<'_>) -> Output {
    Output::Array(m.ids().iter().flatten().copied().collect())
}

fn ids(v: [Expr<'_>; 3]) -> Output {
    Output::Array(v.iter().map(|x| x.id()).collect())
}

/// Validity figures: reach margins, rho^2, det Z per leg and det K.
fn validity(mech: &Mechanism<'_>, det_k: Expr<'_>) -> Output {
    OUTPUT_SCHEMA.value(
        "Validity",
        vec![
            ids(mech.pos.map(|p| p.reach)),
            ids(mech.pos.map(|p| p.rho_sq)),
            ids(mech.pos.map(|p| p.det_z)),
            Output::Scalar(det_k.id()),
        ],
    )
}

/// The names of the entry points of [`build_model`], in order: for checks that need every
/// public name without building the model (the C prefix check of
/// [`crate::generate_c`]); a unit test there keeps it equal to the model's list.
pub(crate) const ENTRY_POINT_NAMES: [&str; 13] = [
    "inverse_kinematics",
    "kinematics",
    "inverse_dynamics_complete",
    "inverse_dynamics_simplified",
    "jacobian",
    "mass_matrix_complete",
    "mass_matrix_simplified",
    "direct_kinematics_track",
    "gravity_torques",
    "regressor",
    "regressor_base",
    "inverse_dynamics_complete_derivatives",
    "inverse_dynamics_simplified_derivatives",
];

fn build_model(params: &RobotParams) -> Model {
    let b = Builder::new();
    let inputs = Inputs::new(&b);
    let mut functions = Vec::new();

    // Inverse kinematics and kinematics share the mechanism.
    let mech = Mechanism::new(&b, params, &inputs);
    let angles = Leg::ALL.map(|leg| leg_angles(params, &inputs, leg, &mech.pos[leg.index()]));
    let angle = |k: usize| ids(angles.map(|a| a[k]));
    functions.push(entry_point(
        "inverse_kinematics",
        "Inverse kinematics (docs/model.md section 4): the nine joint angles \\[rad\\] in \
         (-pi, pi], with the reach margins rho^2 - D^2 and rho^2 of every leg."
            .to_owned(),
        vec![arg_r()],
        result_struct(
            "InverseKinematics",
            vec![
                angle(0),
                angle(1),
                angle(2),
                ids(mech.pos.map(|p| p.reach)),
                ids(mech.pos.map(|p| p.rho_sq)),
            ],
        ),
    ));

    let (_, _, det_k) = mech.k_solve();
    let rate = |k: usize| ids(mech.rates.map(|r| r.omega[k]));
    let acc = |k: usize| ids(mech.rates.map(|r| r.epsilon[k]));
    functions.push(entry_point(
        "kinematics",
        "Inverse kinematics of positions, velocities and accelerations (docs/model.md sections \
         4-5): angles \\[rad\\], rates \\[rad/s\\] and accelerations \\[rad/s^2\\] of all nine \
         joints."
            .to_owned(),
        vec![arg_r(), arg_w(), arg_e()],
        result_struct(
            "Kinematics",
            vec![
                angle(0),
                angle(1),
                angle(2),
                rate(0),
                rate(1),
                rate(2),
                acc(0),
                acc(1),
                acc(2),
                validity(&mech, det_k),
            ],
        ),
    ));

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
        functions.push(entry_point(
            name,
            format!(
                "Inverse dynamics by virtual work (docs/model.md section 6), {what}: actuator \
                 torques \\[N m\\], powers \\[W\\] and rates \\[rad/s\\]."
            ),
            vec![arg_r(), arg_w(), arg_e()],
            result_struct(
                "Dynamics",
                vec![
                    ids(dynamics.tau),
                    ids(dynamics.power),
                    ids(dynamics.omega10),
                    validity(&mech, dynamics.det_k),
                ],
            ),
        ));
    }

    // The entry points of the closed loop (velocity map, mass matrix, direct kinematics),
    // built after the others so that the code of those is unchanged.
    let map = velocity_map(&mech);
    functions.push(entry_point(
        "jacobian",
        "The velocity map omega10 = K w (docs/model.md sections 5 and 11): K and K^-1 \
         (row-major), the singular values of K (largest first) and its inverse condition number \
         sigma_min / sigma_max, with the validity figures."
            .to_owned(),
        vec![arg_r()],
        result_struct(
            "VelocityMap",
            vec![
                row_major(map.k_matrix),
                row_major(map.k_inverse),
                ids(map.singular_values),
                Output::from(map.inverse_condition),
                validity(&mech, map.det_k),
            ],
        ),
    ));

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
        functions.push(entry_point(
            name,
            format!(
                "The forward-dynamics form K^T tau = M e + h of the virtual-work equation \
                 (docs/model.md section 11), {what}: M \\[kg m^2\\] (all nine entries, row-major), \
                 h \\[N m\\] and K (row-major), with the validity figures."
            ),
            vec![arg_r(), arg_w()],
            result_struct(
                "MassMatrix",
                vec![
                    Output::Array(mm.m.iter().flatten().map(|x| x.id()).collect()),
                    Output::from(mm.h),
                    row_major(mm.k_matrix),
                    validity(&mech, mm.det_k),
                ],
            ),
        ));
    }

    let track = direct_kinematics_track(&b, params, TRACK_STEPS);
    functions.push(entry_point(
        "direct_kinematics_track",
        format!(
            "Direct kinematics by tracking (docs/model.md section 11): {TRACK_STEPS} Newton steps \
             on the closure equations z2_i . z3_i = cos(gamma) from the guess, on the rotation \
             group. Returns the final R (row-major), the closure residuals there, the Newton \
             correction -J^-1 f there (its orientation error to first order, \\[rad\\]), \
             det J = -det K det Z_A det Z_B det Z_C and the validity figure of the reduction of \
             phi10 to one turn (at most 1: exact)."
        ),
        vec![arg_phi10(), arg_guess()],
        result_struct(
            "Tracking",
            vec![
                row_major(track.r),
                Output::from(track.residual),
                Output::from(track.correction),
                Output::from(track.det_j),
                Output::from(track.phi10_range),
            ],
        ),
    ));
    // Gravity compensation: the complete inverse dynamics at rest (w = e = 0 as constants, so
    // that every velocity and acceleration term folds away), built last so that the code of
    // the others is unchanged.
    let zero = Vec3::from_const(&b, [0.0; 3]);
    let at_rest = Inputs {
        w: zero,
        e: zero,
        ..inputs
    };
    let holding = inverse_dynamics(&b, params, &at_rest, DynamicModel::Complete);
    functions.push(entry_point(
        "gravity_torques",
        "The actuator torques \\[N m\\] that hold the platform still at orientation R against \
         gravity (docs/model.md section 6, \"At rest\"): the complete model's inverse dynamics \
         at w = e = 0, with every velocity and acceleration term folded away at generation, so \
         cheaper than `inverse_dynamics_complete`. Powers and rates are exactly 0; with the \
         validity figures."
            .to_owned(),
        vec![arg_r()],
        result_struct(
            "Dynamics",
            vec![
                ids(holding.tau),
                ids(holding.power),
                ids(holding.omega10),
                validity(&mech, holding.det_k),
            ],
        ),
    ));
    // The regressor of the complete model, built after the others (their code unchanged).
    let reg = regressor(&b, params, &inputs);
    let y: Vec<NodeId> = reg.y.iter().flatten().map(|x| x.id()).collect();
    functions.push(entry_point(
        "regressor",
        "The regressor Y of the complete inverse dynamics (docs/model.md section 6, \"Linear in \
         the parameters\"): tau = Y theta for the standard parameter vector theta (9 inertial \
         parameters per body, m c and J about O in the body's frame, for the proximal links A, \
         B, C, the distal links A, B, C and the platform, then I_a, f_v, f_c per actuator), so \
         that the parameters can be identified from measured torques by least squares. With \
         the validity figures."
            .to_owned(),
        vec![arg_r(), arg_w(), arg_e()],
        result_struct(
            "Regressor",
            vec![Output::Array(y.clone()), validity(&reg.mech, reg.det_k)],
        ),
    ));
    // The base regressor: the columns of Y that the base parameters keep (no new nodes).
    let base = {
        let graph = b.graph();
        base_parameters(
            &graph,
            &RegressorNodes {
                y: &y,
                reach: reg.mech.pos.map(|p| p.reach.id()),
                det_z: reg.mech.pos.map(|p| p.det_z.id()),
                det_k: reg.det_k.id(),
            },
        )
    };
    let schema = OUTPUT_SCHEMA.resolved(base.len());
    let y_base: Vec<NodeId> = (0..3)
        .flat_map(|i| base.columns.iter().map(|&k| (i, k)).collect::<Vec<_>>())
        .map(|(i, k)| y[STANDARD_PARAMETER_COUNT * i + k])
        .collect();
    functions.push(entry_point_in(
        &schema,
        "regressor_base",
        "The base regressor Y_b (docs/model.md section 6, \"Base parameters\"): the columns of \
         `regressor` that the base parameters keep (`BASE_PARAMETER_NAMES`), so that \
         tau = Y_b theta_b with theta_b the identifiable combinations of the standard \
         parameters; the least-squares problem of identification, without the columns that \
         no measurement can separate. With the validity figures."
            .to_owned(),
        vec![arg_r(), arg_w(), arg_e()],
        "BaseRegressor",
        vec![Output::Array(y_base), validity(&reg.mech, reg.det_k)],
    ));
    // The derivatives of the inverse dynamics, built after the others (their code unchanged).
    for (name, model, what) in [
        (
            "inverse_dynamics_complete_derivatives",
            DynamicModel::Complete,
            "complete model (all seven bodies)",
        ),
        (
            "inverse_dynamics_simplified_derivatives",
            DynamicModel::Simplified,
            "simplified model (distal links as point masses)",
        ),
    ] {
        let d = inverse_dynamics_derivatives(&b, params, &inputs, model);
        let matrix =
            |m: [[Expr<'_>; 3]; 3]| Output::Array(m.iter().flatten().map(|x| x.id()).collect());
        functions.push(entry_point_in(
            &schema,
            name,
            format!(
                "The inverse dynamics of the {what} with its derivatives with respect to the \
                 state (docs/model.md section 11, \"Derivatives of the inverse dynamics\"): tau \
                 \\[N m\\] and d tau / d theta, d tau / d w, d tau / d e (3x3 each, row-major, \
                 `[3 i + k]` = d tau_i / d x_k), theta a small rotation of the platform about the \
                 T0 axes (R becomes R exp(-\\[theta\\]x)), with the validity figures."
            ),
            vec![arg_r(), arg_w(), arg_e()],
            "InverseDynamicsDerivatives",
            vec![
                ids(d.tau),
                matrix(d.d_theta),
                matrix(d.d_w),
                matrix(d.d_e),
                validity(&mech, d.det_k),
            ],
        ));
    }
    Model {
        graph: b.into_graph(),
        functions,
        schema,
        base,
    }
}

/// An entry point returning struct `name` of `schema` with `values` for its fields.
fn entry_point_in(
    schema: &Schema,
    name: &str,
    doc: String,
    args: Vec<Arg>,
    output: &str,
    values: Vec<Output>,
) -> Function {
    entry_point(
        name,
        doc,
        args,
        (output.to_owned(), schema.value(output, values)),
    )
}

/// Operation counts of every entry point for `params`, in the order of the generated file.
///
/// # Errors
/// The error of [`RobotParams::validate`] (naming the field) when `params` is not valid.
pub fn entry_points(params: &RobotParams) -> Result<Vec<EntryPoint>, ParamsError> {
    let model = model_for(params)?;
    // The functions are built by this crate: an invalid one is a generator bug.
    let schedules = model
        .schedules(Precision::F64)
        .unwrap_or_else(|err| panic!("generator built an invalid function: {err}"));
    Ok(schedules
        .iter()
        .map(|s| EntryPoint {
            name: s.function().name.clone(),
            ops: s.counts(),
        })
        .collect())
}

impl Model {
    /// The schedule of every entry point in `precision`, in order: each validated once, for
    /// every printer.
    pub fn schedules(&self, precision: Precision) -> Result<Vec<Schedule<'_>>, IrError> {
        self.functions
            .iter()
            .map(|f| Schedule::new(&self.graph, f, precision))
            .collect()
    }
}

/// `BASE_PARAMETERS` and `BASE_PARAMETER_NAMES`: how many base parameters the model has and
/// the standard parameter each is named after (its first term).
fn base_constants(base: &BaseParameters) -> TokenStream {
    let n = proc_macro2::Literal::usize_unsuffixed(base.len());
    let all = standard_parameters();
    let names = base.columns.iter().map(|&k| all[k].name());
    quote! {
        /// The number of base parameters: the columns of `regressor_base`, the identifiable
        /// combinations of the standard parameters (docs/model.md section 6).
        pub const BASE_PARAMETERS: usize = #n;
        /// Per base parameter, the standard parameter it is named after (its first term; the
        /// others are folded into it, see `agile-wrist identify --explain`).
        pub const BASE_PARAMETER_NAMES: [&str; #n] = [#(#names),*];
    }
}

/// Rust source of the straight-line functions for `params`: pure, deterministic, no IO.
///
/// The text starts with a `// @generated` line naming the generator version and the robot;
/// it is a module body (no inner attributes), so it can be `include!`d into a module.
///
/// # Errors
/// The error of [`RobotParams::validate`] (naming the field) when `params` is not valid:
/// parameters built in code get the loader's checks too.
pub fn generate(params: &RobotParams, options: &Options) -> Result<String, ParamsError> {
    let model = model_for(params)?;
    // The functions are built by this crate: an invalid one is a generator bug.
    let schedules = model
        .schedules(options.precision)
        .unwrap_or_else(|err| panic!("generator built an invalid function: {err}"));
    let types = struct_items(&model.schema, options.precision);
    let base = base_constants(&model.base);
    let bodies = schedules.iter().map(emit_function);
    let total: OpCounts = schedules.iter().map(Schedule::counts).sum();
    let auxiliaries = Auxiliaries::of(&total, options.atan2);
    let shims = shims(options.math, &auxiliaries, options.precision);
    let batch = if options.batch {
        batch_modules(&schedules, options.precision, &auxiliaries)
    } else {
        TokenStream::new()
    };
    let decision = crate::decision::rust_constants();
    let file = quote! {
        #types
        #base
        #decision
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
    let manifest = manifest(
        &model.functions,
        &model.schema,
        options.precision,
        options.math,
    );
    Ok(header + &text + &manifest)
}

/// The manifest of the entry points of `params` in `precision` as a file of its own
/// (`for_each_entry_point!`, see [`crate::emit::manifest`]), for code that is `include!`d (as
/// from a build script), which gets no manifest in [`generate`]'s output: the build script
/// writes it beside the code, and a crate that wants the list `include!`s it.
///
/// # Errors
/// The error of [`RobotParams::validate`] (naming the field) when `params` is not valid.
pub fn generate_manifest(
    params: &RobotParams,
    precision: Precision,
) -> Result<String, ParamsError> {
    let model = model_for(params)?;
    let header = format!(
        "// @generated by agile-wrist-codegen {} from {}; do not edit.\n\
         // Rebuilt by `agile_wrist_codegen::generate_manifest` (from build.rs).\n\n",
        env!("CARGO_PKG_VERSION"),
        params.name.escape_default()
    );
    Ok(standalone_manifest(
        &model.functions,
        &model.schema,
        precision,
        &header,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atan2_option_chooses_the_emitted_function() {
        let params = RobotParams::agile_wrist();
        let branch_free = generate(&params, &Options::default()).unwrap();
        assert!(branch_free.contains("pub fn atan2(y: f64, x: f64) -> f64 {"));
        assert!(!branch_free.contains("f64::atan2("));
        let platform = generate(
            &params,
            &Options {
                atan2: Atan2::Platform,
                ..Options::default()
            },
        )
        .unwrap();
        assert!(platform.contains("fn atan2(y: f64, x: f64) -> f64 {\n    f64::atan2(y, x)\n}"));
        assert!(!platform.contains("pub fn atan2"));
        // Only the shim differs: the entry points call `atan2` either way.
        let bodies = |text: &str| text[..text.find("fn sqrt").expect("shim")].to_string();
        assert!(bodies(&branch_free) == bodies(&platform));
    }
}
