//! The base regressor `tau = Y_b(R, w, e) theta_b` of a robot at one state: the generated
//! `regressor_base` when the generated code models the robot (fixed cost, 780 operations),
//! otherwise the base columns of the reference regressor (72 projections of the inverse
//! dynamics per state; slower, any robot).

use nalgebra::DMatrix;

use agile_wrist::generated::row_major;
use agile_wrist::params::standard::standard_parameters;
use agile_wrist::validity::{all_finite, check, check_motion};
use agile_wrist::{reference, ModelError, PlatformMotion, RobotParams};
use agile_wrist_generated as gen;

use crate::base::BaseParameters;
use crate::example::generated_models;

/// The base regressor of one robot (module documentation).
#[derive(Clone, Debug, PartialEq)]
pub enum BaseRegressor {
    /// The generated `regressor_base` of the example robot.
    Generated,
    /// The columns `columns` (standard parameter indices) of the reference regressor.
    Reference {
        /// The robot.
        params: Box<RobotParams>,
        /// The standard parameters whose columns are the base columns.
        columns: Vec<usize>,
    },
}

impl BaseRegressor {
    /// The base regressor of `params` with the base parameters `base` (those of `params`):
    /// the generated one when it models `params` and has the same base columns.
    pub fn new(params: &RobotParams, base: &BaseParameters) -> Self {
        let all = standard_parameters();
        let same_columns = base.columns.len() == gen::BASE_PARAMETERS
            && base
                .columns
                .iter()
                .zip(gen::BASE_PARAMETER_NAMES)
                .all(|(&k, name)| all[k].name() == name);
        if generated_models(params) && same_columns {
            Self::Generated
        } else {
            Self::Reference {
                params: Box::new(params.clone()),
                columns: base.columns.clone(),
            }
        }
    }

    /// `"generated"` or `"reference"`, for reports.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Generated => "generated",
            Self::Reference { .. } => "reference",
        }
    }

    /// Y_b at `motion`: 3 rows (actuators A, B, C) by one column per base parameter.
    ///
    /// # Errors
    /// The model's errors at `motion` (bad input, unreachable, singular), `Overflow`.
    pub fn at(&self, motion: &PlatformMotion) -> Result<DMatrix<f64>, ModelError> {
        match self {
            Self::Generated => {
                check_motion(motion)?;
                let out =
                    gen::regressor_base(&row_major(&motion.r), &motion.w.into(), &motion.e.into());
                check(&out.validity)?;
                all_finite(out.y.iter())?;
                Ok(DMatrix::from_row_slice(3, gen::BASE_PARAMETERS, &out.y))
            }
            Self::Reference { params, columns } => {
                let y = reference::regressor(params, motion)?;
                Ok(DMatrix::from_fn(3, columns.len(), |i, j| {
                    y[(i, columns[j])]
                }))
            }
        }
    }
}
