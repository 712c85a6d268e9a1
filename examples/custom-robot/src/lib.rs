//! An integrator's crate: the model of its own (non-orthogonal) wrist, generated at build time
//! from `robot.toml` by `build.rs`.

/// The generated functions and types for `robot.toml`.
pub mod robot {
    include!(concat!(env!("OUT_DIR"), "/robot.rs"));
}

/// The same functions with `sqrt` and `atan2` from `libm`, as a `no_std` target builds them.
pub mod robot_libm {
    include!(concat!(env!("OUT_DIR"), "/robot_libm.rs"));
}

/// The parameter file this crate's code was generated from.
pub const ROBOT_TOML: &str = include_str!("../robot.toml");

/// The generated functions and types for `robot_varied.toml`: the same wrist with legs that
/// differ and actuators with rotor inertia and friction (docs/model.md section 6).
pub mod robot_varied {
    include!(concat!(env!("OUT_DIR"), "/robot_varied.rs"));
}

/// The parameter file of [`robot_varied`].
pub const ROBOT_VARIED_TOML: &str = include_str!("../robot_varied.toml");
