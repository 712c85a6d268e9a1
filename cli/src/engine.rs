//! The engine argument `--engine` of every command that evaluates the model: the command
//! line's mirror [`EngineArg`] of the runtime's engines, mapped to them by
//! [`EngineArg::engine`], and the refusal of the generated engine for a robot it was not
//! generated for ([`check_engine`], naming the first parameter that differs).

use agile_wrist::{Engine, GeneratedEngine, ReferenceEngine, RobotParams};

/// The implementation of the model, as chosen with `--engine`: the command line's mirror of
/// the runtime's engines ([`ReferenceEngine`], [`GeneratedEngine`]), so that clap stays out of
/// the library; [`EngineArg::engine`] maps it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, clap::ValueEnum)]
pub enum EngineArg {
    /// The nalgebra reference implementation of docs/model.md, written to be read next to the paper.
    #[default]
    Reference,
    /// The generated straight-line code of `agile-wrist-generated` (see `agile_wrist::generated`);
    /// built for the example robot only.
    Generated,
}

impl EngineArg {
    /// The name used on the command line and in reports (the runtime engine's
    /// [`Engine::name`]).
    pub fn name(self) -> &'static str {
        match self {
            EngineArg::Reference => "reference",
            EngineArg::Generated => "generated",
        }
    }

    /// The runtime's engine for the robot `params`: the reference for any robot, the
    /// generated code for the example robot only ([`check_engine`] refuses another one).
    pub fn engine(self, params: &RobotParams) -> Result<Box<dyn Engine>, EngineMismatch> {
        check_engine(self, params)?;
        Ok(match self {
            EngineArg::Reference => Box::new(ReferenceEngine::new(params.clone())),
            EngineArg::Generated => Box::new(GeneratedEngine),
        })
    }
}

/// The generated engine holds code for one robot only, and was asked for another one.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "the generated engine holds code for the example robot \"{expected}\" only, and this \
     robot is another one: {difference}; use --engine reference, or generate code for this \
     robot with `agile-wrist codegen`"
)]
pub struct EngineMismatch {
    /// Name of the robot the generated code was built for.
    pub expected: String,
    /// The first parameter that differs, with both values (see [`first_difference`]).
    pub difference: String,
}

/// Refuses the generated engine for a robot other than the example robot, naming the first
/// parameter that differs.
pub fn check_engine(engine: EngineArg, params: &RobotParams) -> Result<(), EngineMismatch> {
    let example_robot = RobotParams::agile_wrist();
    let renamed = RobotParams {
        name: example_robot.name.clone(),
        ..params.clone()
    };
    if engine == EngineArg::Generated && renamed != example_robot {
        return Err(EngineMismatch {
            difference: first_difference(&example_robot, params)
                .unwrap_or_else(|| "the parameters differ".to_string()),
            expected: example_robot.name,
        });
    }
    Ok(())
}

/// The first parameter in which `given` differs from `expected`, in the order of the robot
/// file, as `"gravity differs: [0, 0, -9.81] expected, [0, 0, -9.8] given"`; `None` when
/// every number is the same. Numbers are compared as numbers (0 and -0 agree) and shown in
/// their shortest exact form. The name is not compared: it is a label, and the generated code
/// of one robot is right for every robot with the same numbers.
pub fn first_difference(expected: &RobotParams, given: &RobotParams) -> Option<String> {
    numeric_fields(expected)
        .into_iter()
        .zip(numeric_fields(given))
        .find(|((_, a, _), (_, b, _))| a != b)
        .map(|((field, _, a), (_, _, b))| format!("{field} differs: {a} expected, {b} given"))
}

/// Every numeric field of `p`: its name, its numbers and how it is shown.
fn numeric_fields(p: &RobotParams) -> Vec<(String, Vec<f64>, String)> {
    let field = |name: &str, values: &[f64]| (name.to_string(), values.to_vec(), list(values));
    let modes = p.modes.map(f64::from);
    let mut fields = vec![
        field("leg_azimuths", &p.leg_azimuths),
        field("theta_b", &[p.theta_b]),
        field("beta", &[p.beta]),
        field("gamma", &[p.gamma]),
        field("theta_p", &[p.theta_p]),
        field("delta_p", &[p.delta_p]),
        field("r", &[p.r]),
        field("modes", &modes),
        field("gravity", &p.gravity),
    ];
    for (name, body) in [
        ("proximal", &p.proximal),
        ("distal", &p.distal),
        ("platform", &p.platform),
    ] {
        fields.push((
            format!("{name}.mass"),
            vec![body.mass],
            body.mass.to_string(),
        ));
        fields.push((format!("{name}.com"), body.com.to_vec(), list(&body.com)));
        let rows: Vec<String> = body.inertia.iter().map(|row| list(row)).collect();
        fields.push((
            format!("{name}.inertia"),
            body.inertia.concat(),
            format!("[{}]", rows.join(", ")),
        ));
    }
    // Scalars without brackets.
    for (_, values, shown) in &mut fields {
        if let [x] = values.as_slice() {
            *shown = x.to_string();
        }
    }
    fields
}

/// `[a, b, c]` with every number in its shortest exact form.
fn list(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(f64::to_string).collect();
    format!("[{}]", items.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_difference_names_the_field_and_both_values() {
        let expected = RobotParams::agile_wrist();
        assert_eq!(first_difference(&expected, &expected), None);
        let mut given = expected.clone();
        given.name = "another name".into();
        assert_eq!(
            first_difference(&expected, &given),
            None,
            "names are labels"
        );
        given.gravity = [0.0, 0.0, -9.8];
        given.distal.inertia[1][2] = 1e-3;
        assert_eq!(
            first_difference(&expected, &given).as_deref(),
            Some("gravity differs: [0, 0, -9.81] expected, [0, 0, -9.8] given")
        );
        let mut given = expected.clone();
        given.modes[2] = -1;
        assert_eq!(
            first_difference(&expected, &given).as_deref(),
            Some("modes differs: [1, 1, 1] expected, [1, 1, -1] given")
        );
        let mut given = expected.clone();
        given.r = 0.2;
        assert_eq!(
            first_difference(&expected, &given).as_deref(),
            Some("r differs: 0.15 expected, 0.2 given")
        );
        let mut given = expected.clone();
        given.distal.inertia[1][2] = 1e-3;
        let message = first_difference(&expected, &given).expect("differs");
        assert!(
            message.starts_with("distal.inertia differs: [["),
            "{message}"
        );
        assert!(
            message.contains("[0, 0.02025, 0.001], [-0.0064"),
            "{message}"
        );
        assert!(message.ends_with("0.010125]] given"), "{message}");
    }
}
