//! Contact parameters in SI units (report §3.5 gives none): the Hunt–Crossley stiffness k
//! (N/m^1.5) and dissipation c (s/m) of eq. 3.28, the friction coefficients μs, μd, μv (s/m)
//! and transition speed vt (m/s) of eq. 3.29, and the ground plane (height and slope).
//!
//! OpenSim's `stiffness` is a plane-strain modulus E (N/m²), not k: for a sphere of radius R
//! on a plane, both of the same material, k = (4/3)·√R·(E^(2/3)/2)^(3/2) = 0.4714·√R·E
//! (`contact-control-pso.md` §1, from Simbody's `HuntCrossleyForceImpl`).

use crate::error::{ContactError, check};

/// Hunt–Crossley and friction parameters (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactParams {
    /// Hunt–Crossley stiffness k, N/m^1.5 (eq. 3.28).
    pub stiffness_n_per_m1_5: f64,
    /// Dissipation c, s/m (eq. 3.28); restitution e ≈ 1 − c·v_in.
    pub dissipation_s_per_m: f64,
    /// Static friction coefficient μs (the peak, reached at slip speed vt).
    pub mu_static: f64,
    /// Dynamic friction coefficient μd.
    pub mu_dynamic: f64,
    /// Viscous friction coefficient μv, s/m.
    pub mu_viscous_s_per_m: f64,
    /// Transition slip speed vt, m/s.
    pub transition_speed_mps: f64,
}

/// k = (4/3)·√R·(E^(2/3)/2)^(3/2) for a sphere of radius `radius_m` on a plane of the same
/// plane-strain modulus `e_n_per_m2` (OpenSim/Simbody), N/m^1.5.
pub fn stiffness_from_opensim(e_n_per_m2: f64, radius_m: f64) -> f64 {
    (4.0 / 3.0) * radius_m.sqrt() * (e_n_per_m2.powf(2.0 / 3.0) / 2.0).powf(1.5)
}

impl ContactParams {
    /// Parameters with k given directly; every value is checked (k > 0, vt > 0, the others
    /// ≥ 0, μs ≥ μd).
    pub fn new(
        stiffness_n_per_m1_5: f64,
        dissipation_s_per_m: f64,
        mu_static: f64,
        mu_dynamic: f64,
        mu_viscous_s_per_m: f64,
        transition_speed_mps: f64,
    ) -> Result<Self, ContactError> {
        let p = ContactParams {
            stiffness_n_per_m1_5: check("stiffness_n_per_m1_5", stiffness_n_per_m1_5, true)?,
            dissipation_s_per_m: check("dissipation_s_per_m", dissipation_s_per_m, false)?,
            mu_static: check("mu_static", mu_static, false)?,
            mu_dynamic: check("mu_dynamic", mu_dynamic, false)?,
            mu_viscous_s_per_m: check("mu_viscous_s_per_m", mu_viscous_s_per_m, false)?,
            transition_speed_mps: check("transition_speed_mps", transition_speed_mps, true)?,
        };
        if p.mu_static < p.mu_dynamic {
            return Err(ContactError::BadParameter {
                field: "mu_static",
                value: mu_static,
                rule: "must be ≥ mu_dynamic (eq. 3.29 peaks at μs)",
            });
        }
        Ok(p)
    }

    /// Parameters with OpenSim's plane-strain modulus E (N/m²) for spheres of radius R (m).
    pub fn from_opensim(
        e_n_per_m2: f64,
        radius_m: f64,
        dissipation_s_per_m: f64,
        mu_static: f64,
        mu_dynamic: f64,
        mu_viscous_s_per_m: f64,
        transition_speed_mps: f64,
    ) -> Result<Self, ContactError> {
        check("e_n_per_m2", e_n_per_m2, true)?;
        check("radius_m", radius_m, true)?;
        Self::new(
            stiffness_from_opensim(e_n_per_m2, radius_m),
            dissipation_s_per_m,
            mu_static,
            mu_dynamic,
            mu_viscous_s_per_m,
            transition_speed_mps,
        )
    }

    /// SCONE's planar H0918M model (the report's geometry: heel and toe spheres, R = 0.03 m):
    /// E = 2e6 N/m² (k ≈ 1.633e5 N/m^1.5), c = 1 s/m, μs/μd/μv = 0.9/0.8/0.6, vt = 0.1 m/s.
    /// Source: SCONE `H0918M` models (`contact-control-pso.md` §1, table of published sets).
    pub fn scone_h0918m() -> Self {
        ContactParams {
            stiffness_n_per_m1_5: stiffness_from_opensim(2e6, 0.03),
            dissipation_s_per_m: 1.0,
            mu_static: 0.9,
            mu_dynamic: 0.8,
            mu_viscous_s_per_m: 0.6,
            transition_speed_mps: 0.1,
        }
    }
}

/// The ground: a plane (a line in the sagittal plane) through (0, `height_m`) rising at
/// `slope_rad` (counter-clockwise from +x; positive = uphill walking forward).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ground {
    /// Height of the ground at x = 0, m.
    pub height_m: f64,
    /// Slope angle, rad.
    pub slope_rad: f64,
    /// Unit tangent (cos α, sin α).
    tangent: [f64; 2],
    /// Unit upward normal (−sin α, cos α).
    normal: [f64; 2],
}

impl Ground {
    /// A ground plane; the slope must lie in (−π/2, π/2).
    pub fn new(height_m: f64, slope_rad: f64) -> Result<Self, ContactError> {
        if !height_m.is_finite() {
            return Err(ContactError::BadParameter {
                field: "height_m",
                value: height_m,
                rule: "must be a finite number",
            });
        }
        if !(slope_rad.is_finite() && slope_rad.abs() < std::f64::consts::FRAC_PI_2) {
            return Err(ContactError::BadParameter {
                field: "slope_rad",
                value: slope_rad,
                rule: "must lie strictly between −π/2 and π/2",
            });
        }
        let (s, c) = slope_rad.sin_cos();
        Ok(Ground {
            height_m,
            slope_rad,
            tangent: [c, s],
            normal: [-s, c],
        })
    }

    /// Flat ground at y = 0.
    pub fn flat() -> Self {
        Ground {
            height_m: 0.0,
            slope_rad: 0.0,
            tangent: [1.0, 0.0],
            normal: [0.0, 1.0],
        }
    }

    /// Unit tangent (direction of increasing x along the ground).
    pub fn tangent(&self) -> [f64; 2] {
        self.tangent
    }

    /// Unit upward normal.
    pub fn normal(&self) -> [f64; 2] {
        self.normal
    }

    /// Signed distance of point `p` above the ground, m.
    pub fn height_above(&self, p: [f64; 2]) -> f64 {
        (p[0] * self.normal[0]) + (p[1] - self.height_m) * self.normal[1]
    }

    /// Position of `p` along the ground (its projection), m from (0, height_m).
    pub fn along(&self, p: [f64; 2]) -> f64 {
        p[0] * self.tangent[0] + (p[1] - self.height_m) * self.tangent[1]
    }

    /// The ground point at arc position `s`.
    pub fn point_at(&self, s: f64) -> [f64; 2] {
        [s * self.tangent[0], self.height_m + s * self.tangent[1]]
    }
}
