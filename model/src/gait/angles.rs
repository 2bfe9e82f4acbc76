//! Segment and joint angles (SPEC §3), in radians.
//!
//! A segment angle is the direction of the line from its distal to its proximal marker,
//! counter-clockwise from +X (a vertical segment is π/2), unwrapped over time so that a
//! segment passing through ±π does not jump by 2π.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use super::winter::{Marker, MarkerTable};

/// Direction (rad) of the line `distal → proximal`, one value per frame, unwrapped.
pub fn segment_angle(distal: &[[f64; 2]], proximal: &[[f64; 2]]) -> Result<Vec<f64>, String> {
    if distal.len() != proximal.len() {
        return Err(format!(
            "segment markers have different lengths ({} and {})",
            distal.len(),
            proximal.len()
        ));
    }
    let raw = distal
        .iter()
        .zip(proximal)
        .enumerate()
        .map(|(k, (d, p))| {
            let (dx, dy) = (p[0] - d[0], p[1] - d[1]);
            if dx == 0.0 && dy == 0.0 {
                Err(format!(
                    "frame index {k}: coincident markers, angle undefined"
                ))
            } else {
                Ok(dy.atan2(dx))
            }
        })
        .collect::<Result<Vec<f64>, String>>()?;
    Ok(unwrap(&raw))
}

/// Removes 2π jumps between consecutive samples.
pub fn unwrap(angles: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(angles.len());
    let mut offset = 0.0;
    let mut prev: Option<f64> = None;
    for &a in angles {
        if let Some(p) = prev {
            let d = a - p;
            if d > PI {
                offset -= TAU;
            } else if d < -PI {
                offset += TAU;
            }
        }
        prev = Some(a);
        out.push(a + offset);
    }
    out
}

/// Segment angles of the right side and the trunk (rad).
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentAngles {
    /// HAT: hip → rib cage.
    pub hat: Vec<f64>,
    /// Thigh: knee → hip.
    pub thigh: Vec<f64>,
    /// Leg: ankle → fibula head.
    pub leg: Vec<f64>,
    /// Foot: heel → 5th metatarsal.
    pub foot: Vec<f64>,
}

/// Joint angles (rad, clinical signs: flexion and dorsiflexion positive).
#[derive(Debug, Clone, PartialEq)]
pub struct JointAngles {
    /// θ_thigh − θ_HAT.
    pub hip: Vec<f64>,
    /// θ_thigh − θ_leg.
    pub knee: Vec<f64>,
    /// θ_foot − θ_leg + π/2.
    pub ankle: Vec<f64>,
}

impl SegmentAngles {
    /// Segment angles from (normally filtered) marker trajectories.
    pub fn from_markers(t: &MarkerTable) -> Result<Self, String> {
        Ok(Self {
            hat: segment_angle(t.marker(Marker::Hip), t.marker(Marker::RibCage))?,
            thigh: segment_angle(t.marker(Marker::Knee), t.marker(Marker::Hip))?,
            leg: segment_angle(t.marker(Marker::Ankle), t.marker(Marker::Fibula))?,
            foot: segment_angle(t.marker(Marker::Heel), t.marker(Marker::Mt5))?,
        })
    }

    /// Joint angles per SPEC §3.
    pub fn joints(&self) -> JointAngles {
        let zip = |a: &[f64], b: &[f64], c: f64| -> Vec<f64> {
            a.iter().zip(b).map(|(x, y)| x - y + c).collect()
        };
        JointAngles {
            hip: zip(&self.thigh, &self.hat, 0.0),
            knee: zip(&self.thigh, &self.leg, 0.0),
            ankle: zip(&self.foot, &self.leg, FRAC_PI_2),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertical_segment_is_quarter_turn() {
        let a = segment_angle(&[[0.0, 0.0]], &[[0.0, 1.0]]).unwrap();
        assert!((a[0] - FRAC_PI_2).abs() < 1e-15);
        assert!(segment_angle(&[[1.0, 1.0]], &[[1.0, 1.0]]).is_err());
        assert!(segment_angle(&[[0.0, 0.0]], &[]).is_err());
    }

    #[test]
    fn unwrap_removes_jumps() {
        let raw = [3.0, -3.1, -2.9, 3.1];
        let u = unwrap(&raw);
        assert!((u[1] - (-3.1 + TAU)).abs() < 1e-12);
        assert!((u[3] - 3.1).abs() < 1e-12);
        for w in u.windows(2) {
            assert!((w[1] - w[0]).abs() < PI);
        }
    }

    #[test]
    fn joint_signs() {
        // Thigh tilted back-up (hip flexed: knee in front of the hip), leg vertical,
        // foot horizontal: hip and knee flexed, ankle neutral.
        let s = SegmentAngles {
            hat: vec![FRAC_PI_2],
            thigh: vec![FRAC_PI_2 + 0.3],
            leg: vec![FRAC_PI_2],
            foot: vec![0.0],
        };
        let j = s.joints();
        assert!((j.hip[0] - 0.3).abs() < 1e-15);
        assert!((j.knee[0] - 0.3).abs() < 1e-15);
        assert!(j.ankle[0].abs() < 1e-15);
    }
}
