//! The seam to the foot–ground contact of `biped-contact` (report §3.5, eq. 3.28–3.29,
//! generalised force eq. 3.21–3.24): the default contact model (SCONE H0918M parameters on
//! flat ground at y = 0) and the per-foot summary written to the outputs (GRF and centre of
//! pressure; the CoP is 0 when a foot carries no load, as OpenSim writes it, so no NaN ever
//! reaches a file).

use biped_contact::{ContactData, ContactModel, ContactParams, Ground};
use biped_dyn::Model;

use crate::error::SimError;

/// Per-foot outputs of a contact evaluation: index 0 right, 1 left.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FeetForces {
    /// Ground reaction force on each foot (x, y), N.
    pub grf: [[f64; 2]; 2],
    /// Centre of pressure x of each foot, m (0 without load).
    pub cop_x: [f64; 2],
    /// Whether each foot carries load.
    pub loaded: [bool; 2],
}

/// The per-foot summary of `c`.
pub fn feet_forces(c: &ContactData) -> FeetForces {
    let mut f = FeetForces::default();
    for k in 0..2 {
        f.grf[k] = c.feet[k].grf_n;
        if let Some(p) = c.feet[k].cop_m {
            f.cop_x[k] = p[0];
            f.loaded[k] = true;
        }
    }
    f
}

/// The default contact: SCONE H0918M parameters (E = 2e6 N/m², c = 1 s/m, μ 0.9/0.8/0.6,
/// vt = 0.1 m/s; `contact-control-pso.md` §1) on flat ground at y = 0.
pub fn default_contact(model: &Model) -> Result<ContactModel, SimError> {
    ContactModel::new(model, ContactParams::scone_h0918m(), Ground::flat())
        .map_err(|e| SimError::Contact(e.to_string()))
}
