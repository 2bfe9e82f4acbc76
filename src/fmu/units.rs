//! SI units used by the variables, as FMI 2.0 `<Unit>` definitions (base-unit exponents,
//! angles in rad with a degree display unit).

/// Exponents of kg, m, s, A, rad and a display unit (name, factor) if any.
pub struct UnitDefinition {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub rad: i32,
    pub display: Option<(&'static str, f64)>,
}

impl UnitDefinition {
    /// The non-zero SI base-unit exponents, as `<BaseUnit>` attributes.
    pub fn base_exponents(&self) -> Vec<(&'static str, String)> {
        let (kg, m, s, a, rad) = (self.kg, self.m, self.s, self.a, self.rad);
        [("kg", kg), ("m", m), ("s", s), ("A", a), ("rad", rad)]
            .into_iter()
            .filter(|&(_, e)| e != 0)
            .map(|(k, e)| (k, e.to_string()))
            .collect()
    }
}

const DEG: f64 = 57.295_779_513_082_32;

const fn unit(
    name: &'static str,
    kg: i32,
    m: i32,
    s: i32,
    a: i32,
    rad: i32,
    display: Option<(&'static str, f64)>,
) -> UnitDefinition {
    UnitDefinition {
        name,
        kg,
        m,
        s,
        a,
        rad,
        display,
    }
}

pub const UNITS: &[UnitDefinition] = &[
    unit("1", 0, 0, 0, 0, 0, None),
    unit("s", 0, 0, 1, 0, 0, None),
    unit("kg", 1, 0, 0, 0, 0, None),
    unit("m", 0, 1, 0, 0, 0, None),
    unit("m/s", 0, 1, -1, 0, 0, None),
    unit("N", 1, 1, -2, 0, 0, None),
    unit("N.m", 1, 2, -2, 0, 0, None),
    unit("W", 1, 2, -3, 0, 0, None),
    unit("V", 1, 2, -3, -1, 0, None),
    unit("rad", 0, 0, 0, 0, 1, Some(("deg", DEG))),
    unit("rad/s", 0, 0, -1, 0, 1, Some(("deg/s", DEG))),
    unit("rad/s2", 0, 0, -2, 0, 1, Some(("deg/s2", DEG))),
    unit("rad2", 0, 0, 0, 0, 2, None),
    // B_r of the force-velocity relation (optimal lengths per second)
    unit("1/s", 0, 0, -1, 0, 0, None),
    // viscous damping of the passive joint moments: N·m·s/rad
    unit("N.m.s/rad", 1, 2, -1, 0, -1, None),
    // K of the motor: rad/(V·s) = rad·A·s²/(kg·m²)
    unit("rad/(V.s)", -1, -2, 2, 1, 1, None),
    // k_p: V/rad, k_i: V/(rad·s)
    unit("V/rad", 1, 2, -3, -1, -1, None),
    unit("V/(rad.s)", 1, 2, -4, -1, -1, None),
    // the PI integrator z = integral of e dt
    unit("rad.s", 0, 0, 1, 0, 1, None),
    // the raw integrals of J: integral of e^2 dt and of (muscle power)^2 dt
    unit("rad2.s", 0, 0, 1, 0, 2, None),
    unit("W2.s", 2, 4, -5, 0, 0, None),
];

pub fn find(name: &str) -> Option<&'static UnitDefinition> {
    UNITS.iter().find(|u| u.name == name)
}
