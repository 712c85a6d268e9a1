//! The benchmarks' batch of input states (`runtime/benches/common/mod.rs`), free of criterion
//! so that other programs use the same states: the CasADi comparison's `casadi-peer` program
//! (`probes/src/bin/casadi_peer.rs`) writes them for the C harness.

use agile_wrist::generated::row_major;
use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::{PlatformMotion, RobotParams};

use crate::random;

/// Number of states in the random batch.
pub const BATCH_LEN: usize = 1024;

/// Seed of the batch generator (any fixed value: the batch is the same in every run).
pub const SEED: u64 = 0x5EED_A611_E0F1_2009;

/// Largest |Euler angle| \[rad\], |rate| \[rad/s\] and |acceleration| \[rad/s^2\] of the batch.
pub const MAX_ANGLE: f64 = 0.5;
/// See [`MAX_ANGLE`].
pub const MAX_RATE: f64 = 2.0;
/// See [`MAX_ANGLE`].
pub const MAX_ACCELERATION: f64 = 20.0;

/// One input state in both forms: the nalgebra motion (reference, safe wrappers) and the
/// row-major arrays of the raw generated functions, converted before timing.
#[derive(Clone, Copy, Debug)]
pub struct State {
    /// The motion as the reference and the safe wrappers take it.
    pub motion: PlatformMotion,
    /// R = a_P0, row-major (`r[3 i + j] = R[i][j]`).
    pub r: [f64; 9],
    /// Angular velocity, T0 components \[rad/s\].
    pub w: [f64; 3],
    /// Angular acceleration, T0 components \[rad/s^2\].
    pub e: [f64; 3],
}

impl State {
    /// Both forms of `motion`.
    pub fn new(motion: PlatformMotion) -> Self {
        Self {
            motion,
            r: row_major(&motion.r),
            w: motion.w.into(),
            e: motion.e.into(),
        }
    }
}

/// The batch: [`BATCH_LEN`] distinct states drawn by `rand`'s `StdRng` seeded with [`SEED`], Euler angles within
/// +-[`MAX_ANGLE`], rates within +-[`MAX_RATE`], accelerations within +-[`MAX_ACCELERATION`].
///
/// A candidate is kept only when both engines evaluate every entry point at it without error
/// (reachable, away from singularities), so no benchmark times an error path.
pub fn batch() -> Vec<State> {
    batch_of(BATCH_LEN)
}

/// `len` states drawn as [`batch`] draws them (the first [`BATCH_LEN`] are the batch).
pub fn batch_of(len: usize) -> Vec<State> {
    let params = RobotParams::agile_wrist();
    let mut rng = random::Rng::new(SEED);
    let mut states = Vec::with_capacity(len);
    let mut rejected = 0usize;
    while states.len() < len {
        let alpha = rng.triple(MAX_ANGLE);
        let alpha_dot = rng.triple(MAX_RATE);
        let alpha_ddot = rng.triple(MAX_ACCELERATION);
        let motion = PlatformMotion::from_euler(alpha, alpha_dot, alpha_ddot);
        if valid(&params, &motion) {
            states.push(State::new(motion));
        } else {
            rejected += 1;
            assert!(rejected < 100 * len, "almost no random state is valid");
        }
    }
    assert_distinct(&states);
    states
}

/// The example motion of docs/model.md section 8 at its 1,000 instants (999 steps).
pub fn example_motion() -> Vec<State> {
    let states: Vec<State> = agile_wrist::trajectory::EulerMotion::example()
        .sample(999)
        .into_iter()
        .map(|(_, motion)| State::new(motion))
        .collect();
    assert_eq!(states.len(), 1000);
    states
}

fn valid(params: &RobotParams, m: &PlatformMotion) -> bool {
    use agile_wrist::generated as wrappers;
    reference::inverse_kinematics(params, &m.r).is_ok()
        && reference::kinematics(params, m).is_ok()
        && reference::inverse_dynamics(params, m, DynamicModel::Complete).is_ok()
        && reference::inverse_dynamics(params, m, DynamicModel::Simplified).is_ok()
        && wrappers::inverse_kinematics(&m.r).is_ok()
        && wrappers::kinematics(m).is_ok()
        && wrappers::inverse_dynamics(m, DynamicModel::Complete).is_ok()
        && wrappers::inverse_dynamics(m, DynamicModel::Simplified).is_ok()
}

fn assert_distinct(states: &[State]) {
    let mut keys: Vec<[u64; 12]> = states
        .iter()
        .map(|s| {
            let mut k = [0u64; 12];
            for (slot, x) in k.iter_mut().zip(s.r.iter().chain(&s.w)) {
                *slot = x.to_bits();
            }
            k
        })
        .collect();
    keys.sort_unstable();
    keys.dedup();
    assert_eq!(keys.len(), states.len(), "the batch has repeated states");
}
