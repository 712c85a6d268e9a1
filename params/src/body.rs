//! Rigid bodies of docs/model.md sections 6 and 7: thin arcs, disc platforms, added point masses.
//!
//! Every inertia tensor here is about the centre of rotation O, in the body's own frame,
//! row-major, \[kg m^2\].

use crate::trig::{cos_exact, sin_exact};
use crate::Body;

/// Inertia tensor about O of a point mass `mass` \[kg\] at `p` \[m\]: `m (|p|^2 I - p p^T)`.
fn point_mass_inertia(mass: f64, p: [f64; 3]) -> [[f64; 3]; 3] {
    let p_squared = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    let mut inertia = [[0.0; 3]; 3];
    for (row, inertia_row) in inertia.iter_mut().enumerate() {
        for (column, entry) in inertia_row.iter_mut().enumerate() {
            let identity = if row == column { p_squared } else { 0.0 };
            *entry = mass * (identity - p[row] * p[column]);
        }
    }
    inertia
}

/// Entry-wise sum of two 3x3 matrices.
fn add(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut sum = a;
    for (sum_row, b_row) in sum.iter_mut().zip(b) {
        for (entry, b_entry) in sum_row.iter_mut().zip(b_row) {
            *entry += b_entry;
        }
    }
    sum
}

impl Body {
    /// A homogeneous thin circular arc (docs/model.md section 7): mass `mass` \[kg\], radius `radius` \[m\],
    /// angle `angle` \[rad\], in the x-z plane of its frame from z towards x.
    ///
    /// The arc is the set of points r (sin s, 0, cos s), s in [0, t], so
    /// `c = (r/t) (1 - cos t, 0, sin t)` and, about O,
    /// `J_xx = m r^2 (1/2 + sin(2t)/(4t))`, `J_yy = m r^2`, `J_zz = m r^2 (1/2 - sin(2t)/(4t))`,
    /// `J_xz = J_zx = -m r^2 sin(t)^2/(2t)`, the other products zero.
    ///
    /// `angle` must be non-zero (the formulas divide by it); a proximal link uses t = beta in
    /// frame T1, a distal link t = gamma in frame T2.
    pub fn thin_arc(mass: f64, radius: f64, angle: f64) -> Body {
        let (m, r, t) = (mass, radius, angle);
        let m_r2 = m * r * r;
        // Exact trigonometry where the angle allows (cos(pi/2) = 0, not 6e-17).
        let (sin_t, cos_t) = (sin_exact(t), cos_exact(t));
        let half_difference = sin_exact(2.0 * t) / (4.0 * t);
        let j_xz = -m_r2 * sin_t * sin_t / (2.0 * t);
        Body {
            mass: m,
            com: [r / t * (1.0 - cos_t), 0.0, r / t * sin_t],
            inertia: [
                [m_r2 * (0.5 + half_difference), 0.0, j_xz],
                [0.0, m_r2, 0.0],
                [j_xz, 0.0, m_r2 * (0.5 - half_difference)],
            ],
        }
    }

    /// A thin disc platform (docs/model.md section 7): mass `mass` \[kg\], radius `radius` \[m\], normal
    /// along z of its frame (z_P), centre of mass at `com` \[m\] in that frame.
    ///
    /// Its inertia about the centre of mass, `m r^2 diag(1/4, 1/4, 1/2)`, is moved to O by the
    /// parallel-axis theorem: `J_O = J_c + m (|c|^2 I - c c^T)`.
    pub fn disc_platform(mass: f64, radius: f64, com: [f64; 3]) -> Body {
        let m_r2 = mass * radius * radius;
        let about_com = [
            [0.25 * m_r2, 0.0, 0.0],
            [0.0, 0.25 * m_r2, 0.0],
            [0.0, 0.0, 0.5 * m_r2],
        ];
        Body {
            mass,
            com,
            inertia: add(about_com, point_mass_inertia(mass, com)),
        }
    }

    /// This body rigidly joined to a point mass `mass` \[kg\] at `p` \[m\] (body frame).
    ///
    /// Masses add, first moments `m c` add (new centre of mass
    /// `(m c + m_p p) / (m + m_p)`), and the inertia about O gains `m_p (|p|^2 I - p p^T)`.
    /// The total mass must be non-zero for the centre of mass to be defined.
    pub fn with_point_mass(&self, mass: f64, p: [f64; 3]) -> Body {
        let total = self.mass + mass;
        let mut com = [0.0; 3];
        for ((entry, c), p) in com.iter_mut().zip(self.com).zip(p) {
            *entry = (self.mass * c + mass * p) / total;
        }
        Body {
            mass: total,
            com,
            inertia: add(self.inertia, point_mass_inertia(mass, p)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    /// First moment and inertia about O, by the midpoint rule with `n` equal-mass samples of a
    /// body given by `point(k)`: the centre of mass and `sum m_k (|p|^2 I - p p^T)`.
    fn integrate(mass: f64, n: usize, point: impl Fn(usize) -> [f64; 3]) -> Body {
        let dm = mass / n as f64;
        let mut body = Body {
            mass: 0.0,
            com: [0.0; 3],
            inertia: [[0.0; 3]; 3],
        };
        let mut first_moment = [0.0; 3];
        for k in 0..n {
            let p = point(k);
            for (moment, p) in first_moment.iter_mut().zip(p) {
                *moment += dm * p;
            }
            body.inertia = add(body.inertia, point_mass_inertia(dm, p));
            body.mass += dm;
        }
        body.com = first_moment.map(|moment| moment / mass);
        body
    }

    /// Largest absolute entry of the centre of mass and of the inertia tensor.
    fn scales(body: &Body) -> (f64, f64) {
        let com = body.com.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
        let inertia = body
            .inertia
            .iter()
            .flatten()
            .fold(0.0_f64, |s, x| s.max(x.abs()));
        (com, inertia)
    }

    /// Asserts that `actual` matches `expected` to `tolerance` relative to the largest entry.
    fn assert_body_close(actual: &Body, expected: &Body, tolerance: f64, what: &str) {
        let (com_scale, inertia_scale) = scales(expected);
        assert!(
            (actual.mass - expected.mass).abs() <= tolerance * expected.mass,
            "{what}: mass {} != {}",
            actual.mass,
            expected.mass
        );
        for i in 0..3 {
            assert!(
                (actual.com[i] - expected.com[i]).abs() <= tolerance * com_scale,
                "{what}: com[{i}] {} != {}",
                actual.com[i],
                expected.com[i]
            );
            for j in 0..3 {
                assert!(
                    (actual.inertia[i][j] - expected.inertia[i][j]).abs()
                        <= tolerance * inertia_scale,
                    "{what}: inertia[{i}][{j}] {} != {}",
                    actual.inertia[i][j],
                    expected.inertia[i][j]
                );
            }
        }
    }

    #[test]
    fn thin_arc_matches_integral_over_its_points() {
        let (mass, radius, n) = (1.3, 0.17, 10_000);
        for angle in [PI / 2.0, 75.0_f64.to_radians(), 0.3, 1.0, 2.5, PI] {
            let integral = integrate(mass, n, |k| {
                let s = angle * (k as f64 + 0.5) / n as f64;
                [radius * s.sin(), 0.0, radius * s.cos()]
            });
            let arc = Body::thin_arc(mass, radius, angle);
            assert_body_close(&arc, &integral, 1e-8, &format!("arc of angle {angle}"));
        }
    }

    #[test]
    fn disc_platform_matches_integral_over_its_area() {
        let (mass, radius, com) = (2.0, 0.12, [0.01, -0.005, 0.04]);
        // Midpoint rule in the polar coordinates (rho, phi) of the disc, with mass weights
        // proportional to rho; the angular rule is exact for the trigonometric polynomials
        // of degree <= 2 that occur here.
        let (n_rho, n_phi) = (10_000, 8);
        let weight_sum: f64 = (0..n_rho).map(|k| (k as f64 + 0.5) / n_rho as f64).sum();
        let mut integral = Body {
            mass: 0.0,
            com: [0.0; 3],
            inertia: [[0.0; 3]; 3],
        };
        let mut first_moment = [0.0; 3];
        for k in 0..n_rho {
            let rho = radius * (k as f64 + 0.5) / n_rho as f64;
            let dm = mass * ((k as f64 + 0.5) / n_rho as f64) / weight_sum / n_phi as f64;
            for l in 0..n_phi {
                let phi = 2.0 * PI * (l as f64 + 0.5) / n_phi as f64;
                let p = [com[0] + rho * phi.cos(), com[1] + rho * phi.sin(), com[2]];
                for (moment, p) in first_moment.iter_mut().zip(p) {
                    *moment += dm * p;
                }
                integral.inertia = add(integral.inertia, point_mass_inertia(dm, p));
                integral.mass += dm;
            }
        }
        integral.com = first_moment.map(|moment| moment / mass);
        let disc = Body::disc_platform(mass, radius, com);
        assert_body_close(&disc, &integral, 1e-8, "disc platform");
    }

    #[test]
    fn point_masses_add_mass_first_moment_and_inertia() {
        let arc = Body::thin_arc(0.8, 0.12, 1.3);
        let p = [0.05, -0.02, 0.09];
        let q = [-0.03, 0.07, 0.01];
        let joined = arc.with_point_mass(0.3, p).with_point_mass(0.2, q);
        assert_eq!(joined.mass, 0.8 + 0.3 + 0.2);
        for i in 0..3 {
            let first_moment = 0.8 * arc.com[i] + 0.3 * p[i] + 0.2 * q[i];
            assert!((joined.mass * joined.com[i] - first_moment).abs() < 1e-15);
        }
        let expected = add(
            add(arc.inertia, point_mass_inertia(0.3, p)),
            point_mass_inertia(0.2, q),
        );
        assert_eq!(joined.inertia, expected);
    }

    #[test]
    fn point_mass_inertia_is_the_moment_of_a_single_sample() {
        let p = [0.3, -0.4, 1.2];
        let j = point_mass_inertia(2.0, p);
        // The moment of inertia about a unit axis u is m |u x p|^2.
        let u = [0.6, 0.0, 0.8];
        let cross = [
            u[1] * p[2] - u[2] * p[1],
            u[2] * p[0] - u[0] * p[2],
            u[0] * p[1] - u[1] * p[0],
        ];
        let expected = 2.0 * cross.iter().map(|x| x * x).sum::<f64>();
        let mut actual = 0.0;
        for i in 0..3 {
            for k in 0..3 {
                actual += u[i] * j[i][k] * u[k];
            }
        }
        assert!((actual - expected).abs() < 1e-14, "{actual} != {expected}");
    }
}
