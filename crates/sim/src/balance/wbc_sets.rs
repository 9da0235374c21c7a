//! Which spheres the whole-body QP ([`crate::balance::wbc`]) engages and which it lands,
//! from the measured contact, the planned sphere forces at the clock and the gait phase:
//! - a foot is *loaded in the reference* when it is the stance foot, or the trailing foot
//!   before the reference's toe-off (double support);
//! - on a loaded foot, a sphere is **engaged** (its force an unknown of the QP) when its
//!   measured load exceeds `engage_n` (a lighter contact cannot deliver a planned force
//!   at once on the compliant ground);
//! - a sphere of a loaded foot that is not engaged and is within 20 mm of the ground is
//!   **landed** (brought to the static depth of its planned load) when the plan loads it
//!   with more than 20 N, and every sphere of the stance foot is landed between `flat_from`
//!   and `flat_to` of the stance leg's own stride (the foot held flat from foot-flat to
//!   heel-off, so that the ankle keeps its authority over the centre of pressure).
//!
//! Bits follow `biped_contact::SPHERE_NAMES`: right heel, right toe, left heel, left toe.

use biped_contact::ContactData;

use crate::balance::wbc::WbcSettings;

/// Gait state the sets depend on.
#[derive(Debug, Clone, Copy)]
pub struct GaitPhase {
    /// Stance leg, 0 right, 1 left.
    pub stance: usize,
    /// The stance leg's own stride phase (0 at its heel strike).
    pub stance_phase: f64,
    /// Whether the trailing (swing) foot is still loaded in the reference.
    pub trailing_loaded: bool,
}

/// Landing window above the ground, m.
const LAND_WITHIN_M: f64 = 0.02;
/// Planned load from which a sphere is landed, N.
const LAND_FROM_N: f64 = 20.0;

/// (engaged, landing) sphere bits.
pub fn contact_sets(
    set: &WbcSettings,
    cdata: &ContactData,
    f_ref: &[f64; 8],
    g: &GaitPhase,
) -> (u8, u8) {
    let flat = (set.flat_from..set.flat_to).contains(&g.stance_phase);
    let mut engaged = 0;
    let mut landing = 0;
    for (s, sp) in cdata.spheres.iter().enumerate() {
        let leg = s / 2;
        if !(leg == g.stance || g.trailing_loaded) {
            continue;
        }
        if sp.normal_n > set.engage_n {
            engaged |= 1 << s;
        } else if sp.depth_m > -LAND_WITHIN_M
            && (f_ref[2 * s] > LAND_FROM_N || (flat && leg == g.stance))
        {
            landing |= 1 << s;
        }
    }
    (engaged, landing)
}

#[cfg(test)]
mod tests {
    use super::*;
    use biped_contact::SphereForce;

    fn sphere(depth_mm: f64, load: f64) -> SphereForce {
        SphereForce {
            depth_m: depth_mm * 1e-3,
            normal_n: load,
            ..SphereForce::default()
        }
    }

    #[test]
    fn engaged_landed_and_free_spheres() {
        let set = WbcSettings::default();
        // Right heel loaded, right toe 5 mm up, left heel 1 mm in but light, left toe 30 mm up.
        let c = ContactData {
            spheres: [
                sphere(3.0, 400.0),
                sphere(-5.0, 0.0),
                sphere(1.0, 10.0),
                sphere(-30.0, 0.0),
            ],
            ..ContactData::default()
        };
        let f_ref = [400.0, 0.0, 0.0, 0.0, 30.0, 0.0, 300.0, 0.0];
        // Mid-stance of the right leg, the left foot in swing: heel engaged, toe landed flat.
        let g = GaitPhase {
            stance: 0,
            stance_phase: 0.2,
            trailing_loaded: false,
        };
        assert_eq!(contact_sets(&set, &c, &f_ref, &g), (0b0001, 0b0010));
        // Late stance (no flat window, the plan does not load the toe): nothing to land.
        let g = GaitPhase {
            stance_phase: 0.5,
            ..g
        };
        assert_eq!(contact_sets(&set, &c, &f_ref, &g), (0b0001, 0b0000));
        // Double support: the light left heel the plan loads is landed; the left toe 30 mm up
        // is out of reach although the plan loads it.
        let g = GaitPhase {
            trailing_loaded: true,
            ..g
        };
        assert_eq!(contact_sets(&set, &c, &f_ref, &g), (0b0001, 0b0100));
    }
}
