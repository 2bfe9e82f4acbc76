//! The parameter checks the models' `validate` share: each names the variable and the
//! value in its message, so a master's user sees which setting is wrong.

/// `value` finite and > 0.
pub(crate) fn positive(name: &str, value: f64) -> Result<(), String> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(format!("{name} must be finite and > 0, got {value}"))
    }
}

/// `value` finite and >= 0.
pub(crate) fn non_negative(name: &str, value: f64) -> Result<(), String> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(format!("{name} must be finite and >= 0, got {value}"))
    }
}

/// `value` finite and >= 0, where 0 selects the automatic value.
pub(crate) fn non_negative_or_automatic(name: &str, value: f64) -> Result<(), String> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(format!(
            "{name} must be finite and >= 0 (0 = automatic), got {value}"
        ))
    }
}

/// `value` in [0, 1] (NaN is not).
pub(crate) fn fraction(name: &str, value: f64) -> Result<(), String> {
    if value.is_finite() && (0.0..=1.0).contains(&value) {
        Ok(())
    } else {
        Err(format!("{name} must be in [0, 1], got {value}"))
    }
}

/// `value` finite.
pub(crate) fn finite(name: &str, value: f64) -> Result<(), String> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(format!("{name} must be finite, got {value}"))
    }
}
