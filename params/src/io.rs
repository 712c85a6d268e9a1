//! Robot parameters as TOML: every field of [`RobotParams`] under its own name, angles in
//! radians, SI units, inertia tensors as arrays of rows.

use core::fmt::Write as _;
use core::marker::PhantomData;
use std::io::Read as _;
use std::path::Path;

use serde::de::{self, Deserialize, Deserializer, IgnoredAny, SeqAccess, Visitor};

use crate::{Actuator, Body, LegBodies, ParamsError, RobotParams};

/// Largest robot file (or text) accepted \[bytes\]: 1 MiB. A robot file is about 2 KB; the
/// limit keeps a wrong path (`/dev/zero`, a data file) from exhausting memory or time.
pub const MAX_ROBOT_FILE_BYTES: usize = 1 << 20;

impl RobotParams {
    /// Parses robot parameters from TOML text, then [validates](RobotParams::validate) them.
    ///
    /// Unknown fields are rejected, so that a misspelt name is reported rather than ignored, and
    /// so are arrays with more or fewer entries than the field has. Syntax errors, wrong types,
    /// wrong array lengths and unknown fields give [`ParamsError::Toml`] with the 1-based line
    /// and column of the problem in `text`; a missing field gives [`ParamsError::MissingField`]
    /// with its dotted path. A text longer than [`MAX_ROBOT_FILE_BYTES`] is refused with
    /// [`ParamsError::TooLarge`] before it is parsed.
    pub fn from_toml_str(text: &str) -> Result<RobotParams, ParamsError> {
        if text.len() > MAX_ROBOT_FILE_BYTES {
            return Err(ParamsError::TooLarge {
                bytes: text.len(),
                limit: MAX_ROBOT_FILE_BYTES,
            });
        }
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
                "Angle beta of the proximal link [rad], in [0.001, pi - 0.001].",
                "beta",
                self.beta,
            ),
            (
                "Angle gamma of the distal link [rad], in [0.001, pi - 0.001].",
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
        if self.legs.iter().any(|leg| *leg != LegBodies::SHARED) {
            let _ = writeln!(
                out,
                "\n# Links of their own of legs A, B, C, in that order (an empty [[legs]]: the \
                 shared ones)."
            );
            for leg in &self.legs {
                let _ = writeln!(out, "[[legs]]");
                if let Some(proximal) = &leg.proximal {
                    body(
                        &mut out,
                        "legs.proximal",
                        "This leg's proximal link, in its frame T1.",
                        proximal,
                    );
                }
                if let Some(distal) = &leg.distal {
                    body(
                        &mut out,
                        "legs.distal",
                        "This leg's distal link, in its frame T2.",
                        distal,
                    );
                }
            }
        }
        if self.actuators.iter().any(|a| *a != Actuator::NONE) {
            let _ = writeln!(
                out,
                "\n# Actuators A, B, C, in that order: tau += I_a epsilon10 + f_v omega10 + f_c s(omega10),\n\
                 # s(x) = x / sqrt(x^2 + v_s^2) (docs/model.md section 6)."
            );
            for a in &self.actuators {
                let _ = writeln!(out, "[[actuators]]");
                entry(
                    &mut out,
                    "Rotor and gearbox inertia I_a [kg m^2].",
                    "inertia",
                    &float(a.inertia),
                );
                entry(
                    &mut out,
                    "Viscous friction f_v [N m s/rad].",
                    "viscous",
                    &float(a.viscous),
                );
                entry(
                    &mut out,
                    "Coulomb friction f_c [N m].",
                    "coulomb",
                    &float(a.coulomb),
                );
                entry(
                    &mut out,
                    "Rate v_s of the smooth sign [rad/s].",
                    "sign_rate",
                    &float(a.sign_rate),
                );
            }
        }
        out
    }

    /// Reads robot parameters from a TOML file (see [`RobotParams::from_toml_str`]).
    ///
    /// At most [`MAX_ROBOT_FILE_BYTES`] + 1 bytes are read: a larger file (or an endless one,
    /// such as `/dev/zero`) gives [`ParamsError::Io`] naming the file and the limit.
    pub fn load(path: impl AsRef<Path>) -> Result<RobotParams, ParamsError> {
        let path = path.as_ref();
        let io_error = |message: String| ParamsError::Io {
            path: path.to_owned(),
            message: format!("cannot read robot parameters: {message}"),
        };
        let file = std::fs::File::open(path).map_err(|error| io_error(error.to_string()))?;
        let mut bytes = Vec::new();
        // Widening usize -> u64 is lossless on every supported target.
        let cap = MAX_ROBOT_FILE_BYTES as u64 + 1;
        file.take(cap)
            .read_to_end(&mut bytes)
            .map_err(|error| io_error(error.to_string()))?;
        if bytes.len() > MAX_ROBOT_FILE_BYTES {
            return Err(io_error(format!(
                "the file is larger than {MAX_ROBOT_FILE_BYTES} bytes (1 MiB), the limit for a \
                 robot file (which is a few KB)"
            )));
        }
        let text = String::from_utf8(bytes)
            .map_err(|error| io_error(format!("the file is not UTF-8 text: {error}")))?;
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
/// characters) of the start of its span in `text` (line 1, column 1 when it has none), or to
/// [`ParamsError::MissingField`] for a field missing from the document or from a `[table]`,
/// whose only position would be the start of the document or the table's header.
fn toml_error(text: &str, error: &toml::de::Error) -> ParamsError {
    let span = error.span().map_or(0..0, |span| {
        span.start.min(text.len())..span.end.min(text.len())
    });
    if let Some(field) = missing_field(error.message()) {
        // The document's span is empty; a table's is its header `[name]`.
        let spanned = text.get(span.clone()).unwrap_or_default().trim();
        let table = spanned
            .strip_prefix('[')
            .and_then(|rest| rest.strip_suffix(']'))
            .map(str::trim);
        match table {
            _ if spanned.is_empty() => {
                return ParamsError::MissingField {
                    field: field.to_owned(),
                }
            }
            Some(table) => {
                return ParamsError::MissingField {
                    field: format!("{table}.{field}"),
                }
            }
            // An inline table: its position is the useful part.
            None => {}
        }
    }
    let offset = span.start;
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

/// The field name of serde's "missing field `name`" message.
fn missing_field(message: &str) -> Option<&str> {
    message
        .trim_end()
        .strip_prefix("missing field `")?
        .strip_suffix('`')
}

/// Deserializes an array of exactly three `T`: serde's own `[T; 3]` ignores entries past the
/// third, which would silently truncate `leg_azimuths = [0, 1, 2, 3]`.
pub(crate) fn three<'de, D, T>(deserializer: D) -> Result<[T; 3], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    deserializer.deserialize_seq(ThreeVisitor(PhantomData))
}

/// A 3x3 matrix as an array of exactly three rows of exactly three numbers.
pub(crate) fn three_by_three<'de, D>(deserializer: D) -> Result<[[f64; 3]; 3], D::Error>
where
    D: Deserializer<'de>,
{
    three::<D, Three<f64>>(deserializer).map(|rows| rows.map(|row| row.0))
}

/// `[T; 3]` read by [`three`].
struct Three<T>([T; 3]);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Three<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        three(deserializer).map(Three)
    }
}

/// Reads three elements, then counts (without interpreting) any further ones.
struct ThreeVisitor<T>(PhantomData<T>);

impl<'de, T: Deserialize<'de>> Visitor<'de> for ThreeVisitor<T> {
    type Value = [T; 3];

    fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("an array of length 3")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[T; 3], A::Error> {
        let mut element = |index: usize| -> Result<T, A::Error> {
            seq.next_element()?
                .ok_or_else(|| de::Error::invalid_length(index, &self))
        };
        let values = [element(0)?, element(1)?, element(2)?];
        let mut len = 3;
        while seq.next_element::<IgnoredAny>()?.is_some() {
            len += 1;
        }
        if len > 3 {
            return Err(de::Error::invalid_length(len, &self));
        }
        Ok(values)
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
