//! The standard inertial and actuator parameters: the vector `theta` that the inverse dynamics
//! is linear in, `tau = Y(R, w, e) theta` (docs/model.md section 6, "Linear in the
//! parameters").
//!
//! Every body turns about O, so its dynamics depends on its mass only through the first
//! moment `m c` and on its inertia only through the tensor about O: 3 + 6 = 9 numbers per body
//! (mass alone never appears). Per actuator, the rotor inertia and the two friction
//! coefficients enter linearly too; the rate of the smooth sign is a fixed shape parameter,
//! not part of `theta`.
//!
//! The order, which every regressor column and every table of the project follows:
//! proximal links A, B, C, distal links A, B, C, the platform (9 each:
//! `mcx, mcy, mcz, jxx, jxy, jxz, jyy, jyz, jzz`, in the body's frame), then actuators A, B, C
//! (3 each: `ia, fv, fc`): 72 in all.

use crate::{Actuator, Body, Leg, RobotParams};

/// Number of standard parameters: 7 bodies of 9, 3 actuators of 3.
pub const STANDARD_PARAMETER_COUNT: usize = 72;

/// Number of inertial parameters of one body.
pub const BODY_PARAMETER_COUNT: usize = 9;

/// Number of parameters of one actuator.
pub const ACTUATOR_PARAMETER_COUNT: usize = 3;

/// What a standard parameter belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Part {
    /// The proximal link T1 of a leg.
    Proximal(Leg),
    /// The distal link T2 of a leg.
    Distal(Leg),
    /// The platform.
    Platform,
    /// The actuator of a leg.
    Actuator(Leg),
}

impl Part {
    /// The seven bodies, in the order of the standard vector.
    pub const BODIES: [Part; 7] = [
        Part::Proximal(Leg::A),
        Part::Proximal(Leg::B),
        Part::Proximal(Leg::C),
        Part::Distal(Leg::A),
        Part::Distal(Leg::B),
        Part::Distal(Leg::C),
        Part::Platform,
    ];

    /// Name in parameter tables: `proximal_A`, `distal_C`, `platform`, `actuator_B`.
    pub fn name(self) -> String {
        match self {
            Part::Proximal(leg) => format!("proximal_{leg}"),
            Part::Distal(leg) => format!("distal_{leg}"),
            Part::Platform => "platform".to_owned(),
            Part::Actuator(leg) => format!("actuator_{leg}"),
        }
    }
}

/// Which quantity a standard parameter is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// Component `axis` (0 = x, 1 = y, 2 = z) of the first moment `m c` \[kg m\].
    FirstMoment(usize),
    /// Entry (row, column), row <= column, of the inertia tensor about O \[kg m^2\].
    Inertia(usize, usize),
    /// Rotor and gearbox inertia I_a \[kg m^2\].
    RotorInertia,
    /// Viscous friction f_v \[N m s/rad\].
    Viscous,
    /// Coulomb friction f_c \[N m\].
    Coulomb,
}

/// The quantities of a body, in the order of the standard vector.
pub const BODY_QUANTITIES: [Quantity; BODY_PARAMETER_COUNT] = [
    Quantity::FirstMoment(0),
    Quantity::FirstMoment(1),
    Quantity::FirstMoment(2),
    Quantity::Inertia(0, 0),
    Quantity::Inertia(0, 1),
    Quantity::Inertia(0, 2),
    Quantity::Inertia(1, 1),
    Quantity::Inertia(1, 2),
    Quantity::Inertia(2, 2),
];

/// The quantities of an actuator, in the order of the standard vector.
pub const ACTUATOR_QUANTITIES: [Quantity; ACTUATOR_PARAMETER_COUNT] =
    [Quantity::RotorInertia, Quantity::Viscous, Quantity::Coulomb];

impl Quantity {
    /// Name in parameter tables: `mcx`, `jxz`, `ia`, `fv`, `fc`.
    pub fn name(self) -> &'static str {
        const MOMENTS: [&str; 3] = ["mcx", "mcy", "mcz"];
        const INERTIA: [[&str; 3]; 3] = [
            ["jxx", "jxy", "jxz"],
            ["jxy", "jyy", "jyz"],
            ["jxz", "jyz", "jzz"],
        ];
        match self {
            Quantity::FirstMoment(axis) => MOMENTS[axis],
            Quantity::Inertia(row, column) => INERTIA[row][column],
            Quantity::RotorInertia => "ia",
            Quantity::Viscous => "fv",
            Quantity::Coulomb => "fc",
        }
    }

    /// Unit of the parameter.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::FirstMoment(_) => "kg m",
            Quantity::Inertia(..) | Quantity::RotorInertia => "kg m^2",
            Quantity::Viscous => "N m s/rad",
            Quantity::Coulomb => "N m",
        }
    }
}

/// One entry of the standard parameter vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct StandardParameter {
    /// The body or actuator.
    pub part: Part,
    /// The quantity.
    pub quantity: Quantity,
}

impl StandardParameter {
    /// `part.quantity`, e.g. `distal_B.jyz`, `actuator_A.fc`.
    pub fn name(&self) -> String {
        format!("{}.{}", self.part.name(), self.quantity.name())
    }
}

/// The standard parameters in order (module docs).
///
/// ```
/// use agile_wrist_params::standard::{standard_parameters, STANDARD_PARAMETER_COUNT};
/// let all = standard_parameters();
/// assert_eq!(all.len(), STANDARD_PARAMETER_COUNT);
/// assert_eq!(all[0].name(), "proximal_A.mcx");
/// assert_eq!(all[62].name(), "platform.jzz");
/// assert_eq!(all[71].name(), "actuator_C.fc");
/// ```
pub fn standard_parameters() -> Vec<StandardParameter> {
    let bodies = Part::BODIES.into_iter().flat_map(|part| {
        BODY_QUANTITIES
            .into_iter()
            .map(move |quantity| StandardParameter { part, quantity })
    });
    let actuators = Leg::ALL.into_iter().flat_map(|leg| {
        ACTUATOR_QUANTITIES
            .into_iter()
            .map(move |quantity| StandardParameter {
                part: Part::Actuator(leg),
                quantity,
            })
    });
    bodies.chain(actuators).collect()
}

/// The nine standard parameters of a body.
pub fn body_parameters(body: &Body) -> [f64; BODY_PARAMETER_COUNT] {
    BODY_QUANTITIES.map(|q| match q {
        Quantity::FirstMoment(axis) => body.mass * body.com[axis],
        Quantity::Inertia(row, column) => body.inertia[row][column],
        _ => unreachable!("a body has first moments and inertia only"),
    })
}

/// A body with the standard parameters `theta` and the mass `mass` (which the dynamics never
/// sees alone: it only turns the first moment into a centre of mass, `c = (m c) / m`).
pub fn body_from_parameters(theta: &[f64; BODY_PARAMETER_COUNT], mass: f64) -> Body {
    let mut body = Body {
        mass,
        com: [theta[0] / mass, theta[1] / mass, theta[2] / mass],
        inertia: [[0.0; 3]; 3],
    };
    for (q, &value) in BODY_QUANTITIES.iter().zip(theta) {
        if let Quantity::Inertia(row, column) = *q {
            body.inertia[row][column] = value;
            body.inertia[column][row] = value;
        }
    }
    body
}

/// A body that carries one unit standard parameter and nothing else: its column of the
/// regressor is the inverse dynamics of that body alone (linearity). Not a physical body (it
/// is not validated): mass 1 with a unit first moment, or mass 1 and zero first moment with
/// one unit inertia entry (both symmetric entries for a product of inertia).
pub fn unit_body(quantity: Quantity) -> Body {
    let mut body = Body {
        mass: 1.0,
        com: [0.0; 3],
        inertia: [[0.0; 3]; 3],
    };
    match quantity {
        Quantity::FirstMoment(axis) => body.com[axis] = 1.0,
        Quantity::Inertia(row, column) => {
            body.inertia[row][column] = 1.0;
            body.inertia[column][row] = 1.0;
        }
        _ => panic!("{quantity:?} is not a body parameter"),
    }
    body
}

/// A body with no inertial parameters at all (mass 1, so that the centre of mass is defined).
pub const NO_BODY: Body = Body {
    mass: 1.0,
    com: [0.0; 3],
    inertia: [[0.0; 3]; 3],
};

/// The three standard parameters of an actuator.
pub fn actuator_parameters(a: &Actuator) -> [f64; ACTUATOR_PARAMETER_COUNT] {
    [a.inertia, a.viscous, a.coulomb]
}

impl RobotParams {
    /// The standard parameter vector of these parameters (complete model), in the order of
    /// [`standard_parameters`].
    pub fn standard_vector(&self) -> Vec<f64> {
        let mut theta = Vec::with_capacity(STANDARD_PARAMETER_COUNT);
        for part in Part::BODIES {
            theta.extend(body_parameters(self.body(part)));
        }
        for a in &self.actuators {
            theta.extend(actuator_parameters(a));
        }
        theta
    }

    /// These parameters with every body and actuator replaced by the standard vector `theta`
    /// (per-leg links for every leg; each body keeps its mass, see [`body_from_parameters`];
    /// the sign rates are kept). The result is not validated: `theta` need not be physical.
    ///
    /// ```
    /// use agile_wrist_params::RobotParams;
    /// let p = RobotParams::agile_wrist();
    /// let back = p.with_standard_vector(&p.standard_vector());
    /// assert_eq!(back.standard_vector(), p.standard_vector());
    /// ```
    ///
    /// # Panics
    /// If `theta` does not have [`STANDARD_PARAMETER_COUNT`] entries.
    pub fn with_standard_vector(&self, theta: &[f64]) -> RobotParams {
        assert_eq!(
            theta.len(),
            STANDARD_PARAMETER_COUNT,
            "standard vector length"
        );
        let mut out = self.clone();
        let chunk = |k: usize| -> [f64; BODY_PARAMETER_COUNT] {
            core::array::from_fn(|i| theta[BODY_PARAMETER_COUNT * k + i])
        };
        for (k, part) in Part::BODIES.into_iter().enumerate() {
            let body = body_from_parameters(&chunk(k), self.body(part).mass);
            match part {
                Part::Proximal(leg) => out.legs[leg.index()].proximal = Some(body),
                Part::Distal(leg) => out.legs[leg.index()].distal = Some(body),
                Part::Platform => out.platform = body,
                Part::Actuator(_) => unreachable!("not a body"),
            }
        }
        let base = BODY_PARAMETER_COUNT * Part::BODIES.len();
        for (i, a) in out.actuators.iter_mut().enumerate() {
            let k = base + ACTUATOR_PARAMETER_COUNT * i;
            a.inertia = theta[k];
            a.viscous = theta[k + 1];
            a.coulomb = theta[k + 2];
        }
        out
    }

    /// The body `part` (the link of its own of a leg, else the shared one).
    ///
    /// # Panics
    /// If `part` is an actuator.
    pub fn body(&self, part: Part) -> &Body {
        match part {
            Part::Proximal(leg) => self.proximal_of(leg),
            Part::Distal(leg) => self.distal_of(leg),
            Part::Platform => &self.platform,
            Part::Actuator(_) => panic!("an actuator is not a body"),
        }
    }
}
