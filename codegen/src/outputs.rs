//! The output structs of the entry points, described once ([`Schema`]): the Rust printer
//! renders them as `#[repr(C)]` structs of the code's precision, the C printer as typedefs with
//! the same fields in the same order, and the model fills them by name
//! ([`Schema::value`]).

use std::borrow::Cow;

use crate::ir::{FieldSchema, Schema, Shape, StructSchema};

/// The output structs of the generated functions, in the order of the generated files (each
/// after the structs it contains).
pub static OUTPUT_SCHEMA: Schema = Schema {
    structs: Cow::Borrowed(&[
        StructSchema {
            name: "Validity",
            doc: "Figures from which a caller decides whether a result is valid (docs/model.md sections 4-5).",
            fields: Cow::Borrowed(&[
                FieldSchema {
                    name: "reach",
                    doc: "Reach margin rho^2 - D^2 per leg: negative when the leg cannot reach.",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "rho_sq",
                    doc: "rho^2 per leg: zero when the platform axis lies on the actuator axis.",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "det_z",
                    doc: "det Z per leg: zero in a serial (leg) singularity.",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "det_k",
                    doc: "det K: zero in a parallel singularity.",
                    shape: Shape::Scalar,
                },
            ]),
        },
        StructSchema {
            name: "InverseKinematics",
            doc: "Joint angles \\[rad\\], legs A, B, C, and the reach figures of every leg.",
            fields: Cow::Borrowed(&[
                FieldSchema {
                    name: "phi10",
                    doc: "Actuated angles phi10 \\[rad\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "phi21",
                    doc: "Elbow angles phi21 \\[rad\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "phi32",
                    doc: "Platform joint angles phi32 \\[rad\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "reach",
                    doc: "Reach margins rho^2 - D^2.",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "rho_sq",
                    doc: "rho^2.",
                    shape: Shape::Array(3),
                },
            ]),
        },
        StructSchema {
            name: "Kinematics",
            doc: "Angles \\[rad\\], rates \\[rad/s\\] and accelerations \\[rad/s^2\\] of all nine joints, legs A, B, C.",
            fields: Cow::Borrowed(&[
                FieldSchema {
                    name: "phi10",
                    doc: "phi10 \\[rad\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "phi21",
                    doc: "phi21 \\[rad\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "phi32",
                    doc: "phi32 \\[rad\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "omega10",
                    doc: "omega10 \\[rad/s\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "omega21",
                    doc: "omega21 \\[rad/s\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "omega32",
                    doc: "omega32 \\[rad/s\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "epsilon10",
                    doc: "epsilon10 \\[rad/s^2\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "epsilon21",
                    doc: "epsilon21 \\[rad/s^2\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "epsilon32",
                    doc: "epsilon32 \\[rad/s^2\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "validity",
                    doc: "Validity figures.",
                    shape: Shape::Struct("Validity"),
                },
            ]),
        },
        StructSchema {
            name: "Dynamics",
            doc: "Actuator torques \\[N m\\], powers \\[W\\] and rates \\[rad/s\\], legs A, B, C.",
            fields: Cow::Borrowed(&[
                FieldSchema {
                    name: "tau",
                    doc: "tau_i: torque of motor i on its proximal link about +z1 \\[N m\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "power",
                    doc: "p_i = tau_i omega10_i \\[W\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "omega10",
                    doc: "omega10_i \\[rad/s\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "validity",
                    doc: "Validity figures.",
                    shape: Shape::Struct("Validity"),
                },
            ]),
        },
        StructSchema {
            name: "VelocityMap",
            doc: "The velocity map omega10 = K w at one orientation (docs/model.md sections 5 and 11).",
            fields: Cow::Borrowed(&[
                FieldSchema {
                    name: "k_matrix",
                    doc: "K, row-major (`k_matrix[3 i + j] = K[i][j]`): row i is K_i = (z2 x z3)_i / det Z_i.",
                    shape: Shape::Array(9),
                },
                FieldSchema {
                    name: "k_inverse",
                    doc: "K^-1, row-major: maps actuator rates \\[rad/s\\] to w \\[rad/s\\] (T0 components).",
                    shape: Shape::Array(9),
                },
                FieldSchema {
                    name: "singular_values",
                    doc: "Singular values of K, largest first.",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "inverse_condition",
                    doc: "sigma_min / sigma_max: 1 at an isotropic pose, 0 at a parallel singularity\n(may exceed 1 by a rounding error).",
                    shape: Shape::Scalar,
                },
                FieldSchema {
                    name: "validity",
                    doc: "Validity figures (det K is the determinant of `k_matrix`).",
                    shape: Shape::Struct("Validity"),
                },
            ]),
        },
        StructSchema {
            name: "MassMatrix",
            doc: "K^T tau = M e + h at one state (R, w) (docs/model.md section 11).",
            fields: Cow::Borrowed(&[
                FieldSchema {
                    name: "m",
                    doc: "M \\[kg m^2\\], all nine entries, row-major (`m[3 i + j] = M[i][j]`), each\ncomputed on its own: symmetric up to rounding.",
                    shape: Shape::Array(9),
                },
                FieldSchema {
                    name: "h",
                    doc: "h \\[N m\\]: velocity-product and gravity terms, T0 components.",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "k_matrix",
                    doc: "K, row-major.",
                    shape: Shape::Array(9),
                },
                FieldSchema {
                    name: "validity",
                    doc: "Validity figures.",
                    shape: Shape::Struct("Validity"),
                },
            ]),
        },
        StructSchema {
            name: "Tracking",
            doc: "The result of the direct-kinematics tracker: the final iterate and the figures\nfrom which a caller decides whether it converged (docs/model.md section 11).",
            fields: Cow::Borrowed(&[
                FieldSchema {
                    name: "r",
                    doc: "R = a_P0 after the last step, row-major.",
                    shape: Shape::Array(9),
                },
                FieldSchema {
                    name: "residual",
                    doc: "Closure residuals z2_i . z3_i - cos(gamma) at R, legs A, B, C.",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "correction",
                    doc: "The Newton correction -J^-1 f at R \\[rad\\], T0 components: the orientation\nerror of R to first order (the rotation-angle residual).",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "det_j",
                    doc: "det J = -det K det Z_A det Z_B det Z_C at R: zero in a parallel singularity.",
                    shape: Shape::Scalar,
                },
                FieldSchema {
                    name: "phi10_range",
                    doc: "|phi10|^2 / 1e16 (the squared norm of the actuated angles over the squared\nbound 1e8 rad): at most 1 when they are reduced to one turn exactly. Larger:\nthe result is meaningless. (In f32 the angles are not reduced: keep them\nwithin 2 pi.)",
                    shape: Shape::Scalar,
                },
            ]),
        },
        StructSchema {
            name: "Regressor",
            doc: "The regressor Y of the complete inverse dynamics, tau = Y theta, with the validity\nfigures (docs/model.md section 6, \"Linear in the parameters\").",
            fields: Cow::Borrowed(&[
                FieldSchema {
                    name: "y",
                    doc: "Y, row-major: `y[72 i + k]` = d tau_i / d theta_k for actuator i (A, B, C) and\nstandard parameter k (`agile_wrist_params::standard`: 9 per body, proximal A-C,\ndistal A-C, platform, then I_a, f_v, f_c per actuator A-C).",
                    shape: Shape::Array(216),
                },
                FieldSchema {
                    name: "validity",
                    doc: "Validity figures.",
                    shape: Shape::Struct("Validity"),
                },
            ]),
        },
        StructSchema {
            name: "InverseDynamicsDerivatives",
            doc: "Actuator torques and their derivatives with respect to the state (R, w, e) (docs/model.md\nsection 11, \"Derivatives of the inverse dynamics\"). Every matrix is row-major,\n`m[3 i + k]` = d tau_i / d x_k for actuator i (A, B, C).",
            fields: Cow::Borrowed(&[
                FieldSchema {
                    name: "tau",
                    doc: "tau_i: torque of motor i on its proximal link about +z1 \\[N m\\].",
                    shape: Shape::Array(3),
                },
                FieldSchema {
                    name: "d_tau_d_theta",
                    doc: "d tau_i / d theta_k \\[N m / rad\\]: theta a small rotation of the platform about\nthe T0 axes (the attitude becomes exp(\\[theta\\]x) q, R becomes R exp(-\\[theta\\]x)).",
                    shape: Shape::Array(9),
                },
                FieldSchema {
                    name: "d_tau_d_w",
                    doc: "d tau_i / d w_k \\[N m s / rad\\], w in T0 components.",
                    shape: Shape::Array(9),
                },
                FieldSchema {
                    name: "d_tau_d_e",
                    doc: "d tau_i / d e_k \\[N m s^2 / rad\\], e in T0 components.",
                    shape: Shape::Array(9),
                },
                FieldSchema {
                    name: "validity",
                    doc: "Validity figures.",
                    shape: Shape::Struct("Validity"),
                },
            ]),
        },
        StructSchema {
            name: "BaseRegressor",
            doc: "The base regressor Y_b: the columns of Y of the base parameters, tau = Y_b theta_b,\nwith the validity figures (docs/model.md section 6, \"Base parameters\").",
            fields: Cow::Borrowed(&[
                FieldSchema {
                    name: "y",
                    doc: "Y_b, row-major: `y[BASE_PARAMETERS * i + j]` = d tau_i / d theta_b_j for actuator i\n(A, B, C) and base parameter j (`BASE_PARAMETER_NAMES`).",
                    shape: Shape::PerBaseParameter(3),
                },
                FieldSchema {
                    name: "validity",
                    doc: "Validity figures.",
                    shape: Shape::Struct("Validity"),
                },
            ]),
        },
    ]),
};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::Output;
    use crate::{model_for, RobotParams};

    #[test]
    fn every_struct_follows_the_structs_it_contains_and_names_are_unique() {
        for (i, s) in OUTPUT_SCHEMA.structs.iter().enumerate() {
            assert!(
                OUTPUT_SCHEMA.structs[..i].iter().all(|o| o.name != s.name),
                "{} twice",
                s.name
            );
            for (j, field) in s.fields.iter().enumerate() {
                assert!(
                    s.fields[..j].iter().all(|o| o.name != field.name),
                    "{}.{} twice",
                    s.name,
                    field.name
                );
                if let Shape::Struct(t) = field.shape {
                    assert!(
                        OUTPUT_SCHEMA.structs[..i].iter().any(|o| o.name == t),
                        "{}.{} is a {t}, which is not defined before it",
                        s.name,
                        field.name
                    );
                }
                assert!(
                    !field.doc.is_empty(),
                    "{}.{} has no doc",
                    s.name,
                    field.name
                );
            }
        }
    }

    /// The model fills every struct it returns field by field from the schema: same names,
    /// same order, and the return type is the struct.
    #[test]
    fn every_entry_point_returns_a_struct_of_the_schema_in_its_order() {
        let model = model_for(&RobotParams::agile_wrist()).expect("valid robot");
        fn check(output: &Output) {
            let Output::Struct { type_name, fields } = output else {
                return;
            };
            let s = OUTPUT_SCHEMA
                .get(type_name)
                .unwrap_or_else(|| panic!("{type_name} is not in the schema"));
            let names: Vec<&str> = fields.iter().map(|(n, _)| n.as_str()).collect();
            let expected: Vec<&str> = s.fields.iter().map(|f| f.name).collect();
            assert_eq!(names, expected, "{type_name}");
            for (_, item) in fields {
                check(item);
            }
        }
        for f in &model.functions {
            let Output::Struct { type_name, .. } = &f.output else {
                panic!("{} does not return a struct", f.name)
            };
            assert_eq!(&f.return_type, type_name, "{}", f.name);
            check(&f.output);
        }
    }

    #[test]
    #[should_panic(expected = "field `Validity.det_k` is Scalar")]
    fn a_value_of_the_wrong_shape_is_refused() {
        let mut g = crate::expr::graph::Graph::new(&[]);
        let x = g.input(0, 0);
        let three = Output::Array(vec![x, x, x]);
        OUTPUT_SCHEMA.value(
            "Validity",
            vec![three.clone(), three.clone(), three.clone(), three],
        );
    }
}
