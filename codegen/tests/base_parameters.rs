//! The base parameters of the regressor (docs/model.md section 6, "Base parameters"), as the
//! generator finds them: their number, the gap that decides it, and the structure the
//! mechanism implies. The rank is checked independently in `agile-wrist`'s
//! tests/base_parameters.rs (singular values of the reference regressor at other states).

use agile_wrist_codegen::base::BaseParameters;
use agile_wrist_codegen::model_for;
use agile_wrist_params::standard::standard_parameters;
use agile_wrist_params::{Actuator, Body, RobotParams};

fn base(params: &RobotParams) -> BaseParameters {
    model_for(params).expect("valid robot").base
}

/// The index of the standard parameter `name`.
fn index(name: &str) -> usize {
    standard_parameters()
        .iter()
        .position(|p| p.name() == name)
        .unwrap_or_else(|| panic!("no standard parameter {name}"))
}

/// `agile-wrist identify --explain`'s regrouping, for failure messages.
fn explain(b: &BaseParameters) -> String {
    let names = standard_parameters();
    b.combinations
        .iter()
        .map(|c| {
            let terms: Vec<String> = c
                .iter()
                .map(|&(k, x)| format!("{x:+.6} {}", names[k].name()))
                .collect();
            terms.join(" ")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn varied() -> RobotParams {
    let mut p = RobotParams::non_orthogonal_wrist();
    p.legs[1].proximal = Some(Body::thin_arc(0.95, p.r, p.beta));
    p.actuators[2] = Actuator {
        viscous: 0.1,
        ..Actuator::NONE
    };
    p
}

#[test]
fn every_example_has_39_base_parameters_with_a_clear_gap() {
    for p in [
        RobotParams::agile_wrist(),
        RobotParams::non_orthogonal_wrist(),
        varied(),
    ] {
        let b = base(&p);
        assert_eq!(b.len(), 39, "{}:\n{}", p.name, explain(&b));
        assert_eq!(
            b.states,
            agile_wrist_codegen::base::BASE_STATES,
            "{}",
            p.name
        );
        // Kept columns are far from dependent, dropped ones dependent to rounding.
        assert!(
            b.smallest_kept > 1e-2,
            "{}: smallest kept {:e}",
            p.name,
            b.smallest_kept
        );
        assert!(
            b.largest_dropped < 1e-12,
            "{}: largest dropped {:e}",
            p.name,
            b.largest_dropped
        );
        // 18 columns are zero: 6 of each proximal link's 9 parameters never appear.
        assert_eq!(b.unidentifiable.len(), 18, "{}", p.name);
        assert_eq!(b.len() + b.unidentifiable.len() + 15, 72);
    }
}

#[test]
fn the_regrouping_follows_the_mechanism() {
    let b = base(&RobotParams::non_orthogonal_wrist());
    // A proximal link turns about z1 only: m c_z and every inertia entry but J_zz vanish.
    for leg in ["A", "B", "C"] {
        for q in ["mcz", "jxx", "jxy", "jxz", "jyy", "jyz"] {
            assert!(b
                .unidentifiable
                .contains(&index(&format!("proximal_{leg}.{q}"))));
        }
        // The rotor inertia multiplies the same epsilon10 as the proximal link's J_zz.
        let jzz = index(&format!("proximal_{leg}.jzz"));
        let j = b
            .columns
            .iter()
            .position(|&k| k == jzz)
            .expect("J_zz is a base column");
        let ia = index(&format!("actuator_{leg}.ia"));
        let folded = b.combinations[j].iter().find(|&&(k, _)| k == ia);
        assert!(
            matches!(folded, Some(&(_, c)) if (c - 1.0).abs() < 1e-9),
            "{}",
            explain(&b)
        );
        // Friction is identifiable on its own.
        for q in ["fv", "fc"] {
            let k = index(&format!("actuator_{leg}.{q}"));
            let j = b
                .columns
                .iter()
                .position(|&c| c == k)
                .expect("a base column");
            assert_eq!(b.combinations[j], vec![(k, 1.0)]);
        }
    }
    // theta_b of the robot's own theta reproduces its own numbers for a column alone.
    let p = RobotParams::non_orthogonal_wrist();
    let theta = p.standard_vector();
    let theta_b = b.base_vector(&theta);
    let fv = index("actuator_A.fv");
    let j = b
        .columns
        .iter()
        .position(|&c| c == fv)
        .expect("fv is a base column");
    assert_eq!(theta_b[j], theta[fv]);
}
