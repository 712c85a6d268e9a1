//! Robot parameters as TOML: every field of [`RobotParams`] under its own name, angles in
//! radians, SI units, inertia tensors as arrays of rows.

use core::fmt::Write as _;
use std::path::Path;

use crate::{Body, ParamsError, RobotParams};

impl RobotParams {
    /// Parses robot parameters from TOML text, then [validates](RobotParams::validate) them.
    ///
    /// Unknown fields are rejected, so that a misspelt name is reported rather than ignored.
    /// Syntax errors, wrong types and missing or unknown fields give [`ParamsError::Toml`] with
    /// the 1-based line and column of the problem in `text`.
    pub fn from_toml_str(text: &str) -> Result<RobotParams, ParamsError> {
        let params: RobotParams = toml::from_str(text).map_err(|error| toml_error(text, &error))?;
        params.validate()?;
        Ok(params)
    }

    /// These parameters as TOML, with a comment naming the meaning and unit of every field.
    ///
    /// Numbers are written in the shortest form that reads back to the same `f64`, so
    /// parsing the result gives back exactly `self`, bit for bit.
    pub fn to_toml_string(&self) -> String {
        let mut out = String::new();
        out.push_str(
            "# Parameters of a 3-RRR spherical wrist (agile-wrist docs/model.md sections 3 and 7).\n\
             # Units: angles [rad], lengths [m], masses [kg], inertia [kg m^2] about O.\n\n",
        );
        let scalars = [
            (
                "Angle theta_b between z0 and every actuator axis [rad].",
                "theta_b",
                self.theta_b,
            ),
            (
                "Angle beta of the proximal link [rad], in (0, pi).",
                "beta",
                self.beta,
            ),
            (
                "Angle gamma of the distal link [rad], in (0, pi).",
                "gamma",
                self.gamma,
            ),
            (
                "Angle theta_p between z_P and every platform joint axis [rad].",
                "theta_p",
                self.theta_p,
            ),
            (
                "Azimuth offset delta_p of the platform joints of leg i, alpha_i + delta_p [rad].",
                "delta_p",
                self.delta_p,
            ),
            (
                "Radius r of the links [m]: every joint centre lies on the sphere of radius r.",
                "r",
                self.r,
            ),
        ];
        entry(
            &mut out,
            "Human-readable name, written into the header of generated code.",
            "name",
            &string(&self.name),
        );
        entry(
            &mut out,
            "Azimuths alpha_A, alpha_B, alpha_C of the legs about z0 [rad].",
            "leg_azimuths",
            &array(&self.leg_azimuths),
        );
        for (comment, key, value) in scalars {
            entry(&mut out, comment, key, &float(value));
        }
        let modes: Vec<String> = self.modes.iter().map(i8::to_string).collect();
        entry(
            &mut out,
            "Working mode (elbow branch) of legs A, B, C: 1 or -1.",
            "modes",
            &format!("[{}]", modes.join(", ")),
        );
        entry(
            &mut out,
            "Gravitational acceleration in T0 components [m/s^2].",
            "gravity",
            &array(&self.gravity),
        );
        body(
            &mut out,
            "proximal",
            "Proximal link T1 of every leg, in frame T1.",
            &self.proximal,
        );
        body(
            &mut out,
            "distal",
            "Distal link T2 of every leg, in frame T2.",
            &self.distal,
        );
        body(
            &mut out,
            "platform",
            "Moving platform, in frame T_P.",
            &self.platform,
        );
        out
    }

    /// Reads robot parameters from a TOML file (see [`RobotParams::from_toml_str`]).
    pub fn load(path: impl AsRef<Path>) -> Result<RobotParams, ParamsError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|error| ParamsError::Io {
            path: path.to_owned(),
            message: format!("cannot read robot parameters: {error}"),
        })?;
        RobotParams::from_toml_str(&text)
    }

    /// Writes these parameters to a TOML file (see [`RobotParams::to_toml_string`]).
    ///
    /// The parameters are validated first, so that a file is never written that
    /// [`RobotParams::load`] would refuse; on a validation error nothing is written.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), ParamsError> {
        self.validate()?;
        let path = path.as_ref();
        std::fs::write(path, self.to_toml_string()).map_err(|error| ParamsError::Io {
            path: path.to_owned(),
            message: format!("cannot write robot parameters: {error}"),
        })
    }
}

/// Converts a TOML error to [`ParamsError::Toml`], with the 1-based line and column (in
/// characters) of the start of its span in `text` (line 1, column 1 when it has none).
fn toml_error(text: &str, error: &toml::de::Error) -> ParamsError {
    let offset = error.span().map_or(0, |span| span.start).min(text.len());
    // A span never splits a character; step back to a boundary all the same.
    let offset = (0..=offset)
        .rev()
        .find(|&i| text.is_char_boundary(i))
        .unwrap_or(0);
    let before = &text[..offset];
    let line_start = before.rfind('\n').map_or(0, |newline| newline + 1);
    ParamsError::Toml {
        line: before.matches('\n').count() + 1,
        column: before[line_start..].chars().count() + 1,
        message: error.message().trim_end().to_owned(),
    }
}

/// Appends `# comment` and `key = value`.
fn entry(out: &mut String, comment: &str, key: &str, value: &str) {
    // Writing into a String cannot fail.
    let _ = writeln!(out, "# {comment}\n{key} = {value}");
}

/// Appends the table `[name]` of a body.
fn body(out: &mut String, name: &str, comment: &str, body: &Body) {
    let _ = writeln!(out, "\n# {comment}\n[{name}]");
    entry(out, "Mass [kg].", "mass", &float(body.mass));
    entry(
        out,
        "Centre of mass in the body frame [m].",
        "com",
        &array(&body.com),
    );
    let rows: Vec<String> = body
        .inertia
        .iter()
        .map(|row| format!("    {},\n", array(row)))
        .collect();
    entry(
        out,
        "Inertia tensor about O in the body frame [kg m^2], one row per line.",
        "inertia",
        &format!("[\n{}]", rows.concat()),
    );
}

/// A TOML float that parses back to exactly `value`.
///
/// Rust's `Debug` form of a finite `f64` is the shortest decimal that round-trips and always
/// has a `.` or an exponent (`1.0`, `0.15`, `1e-7`, `-0.0`), which is valid TOML; the
/// non-finite values get TOML's spellings.
fn float(value: f64) -> String {
    if value.is_nan() {
        if value.is_sign_negative() {
            "-nan"
        } else {
            "nan"
        }
        .to_owned()
    } else if value.is_infinite() {
        if value > 0.0 { "inf" } else { "-inf" }.to_owned()
    } else {
        format!("{value:?}")
    }
}

/// A one-line TOML array of floats.
fn array(values: &[f64]) -> String {
    let values: Vec<String> = values.iter().map(|&value| float(value)).collect();
    format!("[{}]", values.join(", "))
}

/// A TOML basic string: `"`, `\` and control characters escaped.
fn string(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", u32::from(c));
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parses without validating.
    fn parse(text: &str) -> RobotParams {
        match toml::from_str(text) {
            Ok(params) => params,
            Err(error) => panic!("{error}\n{text}"),
        }
    }

    /// Bit patterns of every float of `params`, to compare -0.0 and NaN exactly.
    fn bits(params: &RobotParams) -> Vec<u64> {
        let mut bits: Vec<u64> = params
            .leg_azimuths
            .iter()
            .chain([
                &params.theta_b,
                &params.beta,
                &params.gamma,
                &params.theta_p,
                &params.delta_p,
                &params.r,
            ])
            .chain(&params.gravity)
            .map(|x| x.to_bits())
            .collect();
        for body in [&params.proximal, &params.distal, &params.platform] {
            bits.push(body.mass.to_bits());
            bits.extend(body.com.iter().map(|x| x.to_bits()));
            bits.extend(body.inertia.iter().flatten().map(|x| x.to_bits()));
        }
        bits
    }

    #[test]
    fn awkward_floats_and_names_round_trip_bit_for_bit() {
        let mut params = RobotParams::non_orthogonal_wrist();
        params.name = "Wrist \"B\" \\ tab\t new\nline \u{1} bell\u{7f} — ünïcode".to_owned();
        params.leg_azimuths = [-0.0, 5e-324, f64::MAX];
        params.theta_b = f64::MIN_POSITIVE;
        params.theta_p = 1e-7;
        params.delta_p = 1e16;
        params.r = 123456789.0;
        params.gravity = [0.1 + 0.2, -1e300, 1.0 / 3.0];
        params.modes = [1, -1, -128];
        params.platform.inertia[0][1] = f64::INFINITY;
        params.platform.inertia[1][0] = f64::NEG_INFINITY;
        let text = params.to_toml_string();
        let back = parse(&text);
        assert_eq!(back, params, "{text}");
        assert_eq!(bits(&back), bits(&params), "{text}");
        params.platform.com[2] = f64::NAN;
        let back = parse(&params.to_toml_string());
        assert!(back.platform.com[2].is_nan());
    }

    #[test]
    fn error_position_counts_characters_from_one() {
        let text = "name = \"ü\"\nleg_azimuths = [0.0, 1.0, x]\n";
        let Err(error) = toml::from_str::<RobotParams>(text) else {
            panic!("parsed");
        };
        match toml_error(text, &error) {
            ParamsError::Toml { line, column, .. } => assert_eq!((line, column), (2, 27)),
            other => panic!("{other:?}"),
        }
        let text = "name = \"ü\" x";
        let Err(error) = toml::from_str::<RobotParams>(text) else {
            panic!("parsed");
        };
        match toml_error(text, &error) {
            ParamsError::Toml { line, column, .. } => assert_eq!((line, column), (1, 12)),
            other => panic!("{other:?}"),
        }
    }
}
