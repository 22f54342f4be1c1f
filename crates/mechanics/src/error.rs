//! Errors of the mechanics solvers. Every variant names what was wrong and where (which contact,
//! which field), so a caller can show it to a person without more context.

/// An input the solvers cannot work with, or a solver that could not finish.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MechanicsError {
    /// A grasp needs at least one contact.
    #[error("a grasp needs at least one contact")]
    NoContacts,
    /// A field of one contact is unusable (zero normal, non-finite coordinate, ...).
    #[error("contact {index}: {field}: {message}")]
    Contact {
        /// The contact, numbered from 0.
        index: usize,
        /// The offending field.
        field: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// A grasp-wide parameter is out of range.
    #[error("{field}: {message}")]
    Parameter {
        /// The parameter.
        field: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// A numerical method hit its iteration cap or lost its footing.
    #[error("{method}: {message}")]
    Numerical {
        /// The method that failed.
        method: &'static str,
        /// How it failed.
        message: String,
    },
}

impl MechanicsError {
    pub(crate) fn contact(index: usize, field: &'static str, message: impl Into<String>) -> Self {
        MechanicsError::Contact {
            index,
            field,
            message: message.into(),
        }
    }

    pub(crate) fn parameter(field: &'static str, message: impl Into<String>) -> Self {
        MechanicsError::Parameter {
            field,
            message: message.into(),
        }
    }
}

/// Checks that a grasp-wide scalar is finite, and returns it.
pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, MechanicsError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(MechanicsError::parameter(
            field,
            format!("must be a finite number, got {value}"),
        ))
    }
}

/// Checks that a grasp-wide scalar is finite and not negative.
pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<f64, MechanicsError> {
    let v = finite(field, value)?;
    if v < 0.0 {
        return Err(MechanicsError::parameter(
            field,
            format!("must be >= 0, got {v}"),
        ));
    }
    Ok(v)
}

/// Checks that a grasp-wide scalar is finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, MechanicsError> {
    let v = finite(field, value)?;
    if v <= 0.0 {
        return Err(MechanicsError::parameter(
            field,
            format!("must be > 0, got {v}"),
        ));
    }
    Ok(v)
}
