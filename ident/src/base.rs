//! The base parameters of a robot, named: which combinations of standard parameters the
//! torques determine (docs/model.md section 6, "Base parameters").

use agile_wrist::params::standard::{standard_parameters, StandardParameter};
use agile_wrist::RobotParams;
pub use agile_wrist_codegen::base::BaseParameters;
use agile_wrist_codegen::ParamsError;

/// The base parameters of `params` (the generator's analysis: its regressor stacked over 300
/// regular states, columns kept in the order of the standard vector).
///
/// # Errors
/// The validation error of `params`.
pub fn base_parameters(params: &RobotParams) -> Result<BaseParameters, ParamsError> {
    Ok(agile_wrist_codegen::model_for(params)?.base)
}

/// One base parameter: its name (the standard parameter it is named after) and its terms.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseParameter {
    /// The standard parameter it is named after (its first term, coefficient 1).
    pub name: String,
    /// The standard parameters it combines, with their coefficients.
    pub terms: Vec<(StandardParameter, f64)>,
}

impl BaseParameter {
    /// `proximal_A.jzz + 1 actuator_A.ia - 0.5 platform.jyy`: the regrouping, one line.
    pub fn explain(&self) -> String {
        let mut out = String::new();
        for (i, (p, c)) in self.terms.iter().enumerate() {
            let name = p.name();
            if i == 0 && *c == 1.0 {
                out.push_str(&name);
            } else {
                let sign = if *c < 0.0 { '-' } else { '+' };
                out.push_str(&format!(" {sign} {:.6} {name}", c.abs()));
            }
        }
        out
    }
}

/// The base parameters of `base`, named.
pub fn named(base: &BaseParameters) -> Vec<BaseParameter> {
    let all = standard_parameters();
    base.combinations
        .iter()
        .map(|terms| BaseParameter {
            name: all[terms[0].0].name(),
            terms: terms.iter().map(|&(k, c)| (all[k], c)).collect(),
        })
        .collect()
}

/// The regrouping as text: one line per base parameter, then the standard parameters that no
/// measurement of torques can determine (`agile-wrist identify --explain`).
pub fn explain(base: &BaseParameters) -> String {
    let all = standard_parameters();
    let mut out = format!(
        "{} base parameters (of {} standard; rank from {} states, smallest kept residual {:.3e}, \
         largest dropped {:.3e}):\n",
        base.len(),
        all.len(),
        base.states,
        base.smallest_kept,
        base.largest_dropped
    );
    for p in named(base) {
        out.push_str(&format!("  {:<18} = {}\n", p.name, p.explain()));
    }
    let none: Vec<String> = base.unidentifiable.iter().map(|&k| all[k].name()).collect();
    out.push_str(&format!(
        "not identifiable (they move nothing): {}\n",
        none.join(", ")
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_example_robot_has_39_named_base_parameters() {
        let base = base_parameters(&RobotParams::agile_wrist()).expect("valid");
        let text = explain(&base);
        assert!(
            text.starts_with("39 base parameters (of 72 standard"),
            "{text}"
        );
        // The rotor inertia is folded into the proximal link's J_zz, which names it.
        let line = text
            .lines()
            .find(|l| l.trim_start().starts_with("proximal_A.jzz"))
            .expect("proximal_A.jzz is a base parameter");
        assert!(line.contains("+ 1.000000 actuator_A.ia"), "{line}");
        assert!(
            text.contains("not identifiable (they move nothing): proximal_A.mcz"),
            "{text}"
        );
    }
}
