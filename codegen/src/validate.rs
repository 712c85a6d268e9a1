//! The generator's own check of its input: parameters built in code, not read by the loader,
//! reach the generator unchecked, and the model's constants (1 / sin(beta), cos(gamma),
//! masses times centres of mass, ...) are only finite for the ranges that
//! [`RobotParams::validate`] enforces (`agile_wrist_params::limits`). Every public entry of
//! the generator ([`crate::generate()`], [`crate::generate_c()`], [`crate::entry_points`],
//! [`crate::model_for`]) goes through [`checked`], so a bad parameter set gives the loader's
//! typed error naming the field instead of a panic deep inside the graph builder.

use crate::{ParamsError, RobotParams};

/// `Ok(params)` when the loader would accept `params`; otherwise the loader's error, which
/// names the offending field (`"beta"`, `"platform.inertia[0][0]"`, `modes[1]`, ...).
///
/// The one definition of "valid" is the loader's; this function only makes the generator
/// call it.
pub(crate) fn checked(params: &RobotParams) -> Result<&RobotParams, ParamsError> {
    params.validate()?;
    Ok(params)
}
