//! Parsers of the command-line values made of several numbers (`--phi10 A,B,C`, `--near
//! qw,qx,qy,qz`, `--initial ...`, `--torsion ...`): each returns a message that names what
//! is wrong, which clap shows as a usage error (exit code 2).

use nalgebra::{Quaternion, UnitQuaternion};

use crate::motion_file::NORM_TOLERANCE;

/// The comma-separated numbers of `text`, all finite; `what` names the value in messages.
pub fn numbers(text: &str, what: &str) -> Result<Vec<f64>, String> {
    text.split(',')
        .enumerate()
        .map(|(k, field)| {
            let field = field.trim();
            let value: f64 = field.parse().map_err(|_| {
                let shown = if field.is_empty() { "(empty)" } else { field };
                format!("number {} of {what}, `{shown}`, is not a number", k + 1)
            })?;
            if value.is_finite() {
                Ok(value)
            } else {
                Err(format!(
                    "number {} of {what}, `{field}`, is not a finite number",
                    k + 1
                ))
            }
        })
        .collect()
}

/// Exactly `N` comma-separated finite numbers.
pub fn fixed<const N: usize>(text: &str, what: &str) -> Result<[f64; N], String> {
    let values = numbers(text, what)?;
    <[f64; N]>::try_from(values.as_slice()).map_err(|_| {
        format!(
            "{what} takes {N} comma-separated numbers, got {} (`{text}`)",
            values.len()
        )
    })
}

/// A unit quaternion from `(qw, qx, qy, qz)`: norms within [`NORM_TOLERANCE`] of 1 are
/// renormalised (as in the motion file of `torques`), others refused.
pub fn unit_quaternion(values: [f64; 4], what: &str) -> Result<UnitQuaternion<f64>, String> {
    let raw = Quaternion::new(values[0], values[1], values[2], values[3]);
    let norm = raw.norm();
    if (norm - 1.0).abs() > NORM_TOLERANCE {
        return Err(format!(
            "{what} (qw, qx, qy, qz) has norm {norm}; a unit quaternion is needed (norms within \
             {NORM_TOLERANCE:e} of 1 are renormalised)"
        ));
    }
    Ok(UnitQuaternion::new_normalize(raw))
}

/// `--phi10 A,B,C`: the three actuated angles \[rad\].
pub fn parse_phi10(text: &str) -> Result<[f64; 3], String> {
    fixed::<3>(text, "--phi10")
}

/// `--near qw,qx,qy,qz`: an attitude (platform to T0 components).
pub fn parse_near(text: &str) -> Result<UnitQuaternion<f64>, String> {
    unit_quaternion(fixed::<4>(text, "--near")?, "--near")
}

/// A number as text that reads back to the same `f64`: the shortest such decimal, in
/// exponent form outside [1e-4, 1e16) so that tiny numbers stay short; `-0` is written `0`.
pub fn format_number(x: f64) -> String {
    let x = x + 0.0;
    if x == 0.0 || (1e-4..1e16).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_of_numbers_are_parsed_or_refused_by_position() {
        assert_eq!(parse_phi10(" -0.5, 0.25 ,1e-3"), Ok([-0.5, 0.25, 1e-3]));
        let e = parse_phi10("0.1,x,0.3").expect_err("x");
        assert!(e.contains("number 2 of --phi10, `x`"), "{e}");
        let e = parse_phi10("0.1,0.2").expect_err("two");
        assert!(e.contains("takes 3") && e.contains("got 2"), "{e}");
        let e = parse_phi10("0.1,NaN,0.3").expect_err("NaN");
        assert!(e.contains("not a finite number"), "{e}");
        let e = parse_phi10("0.1,,0.3").expect_err("empty");
        assert!(e.contains("(empty)"), "{e}");
    }

    #[test]
    fn quaternions_are_renormalised_within_the_tolerance_only() {
        let q = parse_near("1.0000005,0,0,0").expect("within 1e-6");
        assert_eq!(q.into_inner(), Quaternion::new(1.0, 0.0, 0.0, 0.0));
        let e = parse_near("1.00001,0,0,0").expect_err("beyond 1e-6");
        assert!(e.contains("norm 1.00001"), "{e}");
        assert!(parse_near("0,0,0,0").is_err());
    }

    #[test]
    fn numbers_are_written_so_that_they_read_back_exactly() {
        for x in [
            0.0,
            -0.0,
            1.0,
            -0.123_456_789_012_345_68,
            2.2e-16,
            1e-300,
            3e20,
            0.5e-4,
        ] {
            let text = format_number(x);
            assert_eq!(text.parse::<f64>(), Ok(x + 0.0), "{text}");
        }
        assert_eq!(format_number(-0.0), "0");
        assert_eq!(format_number(2.5e-16), "2.5e-16");
        assert_eq!(format_number(0.25), "0.25");
    }
}
