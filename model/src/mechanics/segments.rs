//! Segment parameters: Winter, *Biomechanics and Motor Control of Human Movement*,
//! Table 4.1 (anthropometric data), for the four segment types of the 7-segment model.
//!
//! Source rows (shared/data/winter_table_4_1_segments.tsv, columns Mass, CM prox, Rg CM):
//!
//! | segment | definition | mass / body mass | CoM / length from proximal | Rg about CoM / length |
//! |---|---|---|---|---|
//! | foot  | LMAL–MT2 | 0.0145 | 0.500 | 0.475 |
//! | leg   | KJC–MMAL | 0.0465 | 0.433 | 0.302 |
//! | thigh | GTR–KJC  | 0.100  | 0.433 | 0.323 |
//! | HAT   | GTR–SJC  | 0.678  | 0.626 | 0.496 |
//!
//! The masses add up to the whole body: 0.678 + 2 (0.100 + 0.0465 + 0.0145) = 1.
//! Proximal ends: foot ankle, leg knee, thigh hip, HAT hip (greater trochanter).

/// Gravitational acceleration g (m/s²); gravity is −g ŷ.
pub const GRAVITY: f64 = 9.81;

/// The paper's body mass (kg), SPEC §4 default.
pub const DEFAULT_BODY_MASS: f64 = 57.75;

/// The body mass Winter's own tables were computed with (kg).
pub const WINTER_BODY_MASS: f64 = 56.7;

/// One row of Winter's Table 4.1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentFractions {
    /// Segment mass / body mass.
    pub mass: f64,
    /// Distance of the centre of mass from the proximal end / segment length.
    pub com_from_proximal: f64,
    /// Radius of gyration about the centre of mass / segment length.
    pub gyration_about_com: f64,
}

/// Winter Table 4.1, "Foot" (LMAL–MT2).
pub const FOOT: SegmentFractions = SegmentFractions::row(0.0145, 0.5, 0.475);

/// Winter Table 4.1, "Leg" (KJC–MMAL).
pub const LEG: SegmentFractions = SegmentFractions::row(0.0465, 0.433, 0.302);

/// Winter Table 4.1, "Thigh" (GTR–KJC).
pub const THIGH: SegmentFractions = SegmentFractions::row(0.100, 0.433, 0.323);

/// Winter Table 4.1, "HAT" (head, arms and trunk; GTR–SJC).
pub const HAT: SegmentFractions = SegmentFractions::row(0.678, 0.626, 0.496);

/// Length of the HAT segment (greater trochanter → shoulder joint) relative to the
/// thigh + leg length, from Winter's Fig. 4.1 segment lengths as fractions of the body
/// height H: HAT 0.818H − 0.530H = 0.288H, thigh 0.245H, leg 0.246H. The trial has no
/// shoulder marker (the rib-cage marker gives only the HAT *direction*), so the
/// shoulder is placed along the hip → rib-cage line at this length.
pub const HAT_LENGTH_PER_LOWER_LIMB: f64 = 0.288 / (0.245 + 0.246);

/// Mass and rotational inertia of one segment of a given body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentInertia {
    /// m (kg).
    pub mass: f64,
    /// I about the centre of mass, I = m (ρ L)² (kg·m²).
    pub inertia: f64,
}

impl SegmentFractions {
    /// A row of Table 4.1 in its column order: mass, CM prox and Rg CM (fractions).
    const fn row(mass: f64, com_from_proximal: f64, gyration_about_com: f64) -> Self {
        SegmentFractions {
            mass,
            com_from_proximal,
            gyration_about_com,
        }
    }

    /// m = fraction · M, I = m (ρ L)² for a segment of length `length` (m).
    pub fn inertia(&self, body_mass: f64, length: f64) -> SegmentInertia {
        let mass = self.mass * body_mass;
        let radius = self.gyration_about_com * length;
        SegmentInertia {
            mass,
            inertia: mass * radius * radius,
        }
    }
}

/// The human's whole-body parameter (SPEC §4): the body mass. Segment lengths come from
/// the gait trial ([`crate::gait::SegmentLengths`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyParameters {
    /// M (kg).
    pub mass: f64,
}

impl Default for BodyParameters {
    fn default() -> Self {
        BodyParameters {
            mass: DEFAULT_BODY_MASS,
        }
    }
}

impl BodyParameters {
    pub fn new(mass: f64) -> Self {
        BodyParameters { mass }
    }

    /// Checks that the body mass is positive and finite.
    pub fn validate(&self) -> Result<(), String> {
        if self.mass.is_finite() && self.mass > 0.0 {
            Ok(())
        } else {
            Err(format!(
                "body mass must be positive and finite, got {}",
                self.mass
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_masses_add_up_to_the_body() {
        let total = HAT.mass + 2.0 * (THIGH.mass + LEG.mass + FOOT.mass);
        assert!((total - 1.0).abs() < 1e-12);
    }

    #[test]
    fn inertia_is_mass_times_radius_squared() {
        let s = THIGH.inertia(50.0, 0.4);
        assert!((s.mass - 5.0).abs() < 1e-12);
        assert!((s.inertia - 5.0 * (0.323f64 * 0.4).powi(2)).abs() < 1e-12);
    }
}
