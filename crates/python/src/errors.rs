//! Rust errors as Python exceptions: `RuntimeError` for a numerical failure (a factorisation
//! that fails, an iteration that does not converge, a surface that cannot be extracted),
//! `OSError` for a file that cannot be read or written, `ValueError` for everything else (the
//! input is wrong). The message is the Rust error's, with its causes.

use std::error::Error;

use meridian_geodesics::GeodesicsError;
use meridian_mesh_core::MeshError;
use meridian_operators::OperatorsError;
use meridian_parameterization::ParameterizationError;
use meridian_reconstruction::ReconstructionError;
use pyo3::PyErr;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};

/// What kind of failure an error (or one of its causes) is.
enum Kind {
    Input,
    Numerical,
    Os,
}

fn kind_of(e: &(dyn Error + 'static)) -> Kind {
    let mut cur: Option<&(dyn Error + 'static)> = Some(e);
    while let Some(err) = cur {
        if let Some(o) = err.downcast_ref::<OperatorsError>()
            && matches!(
                o,
                OperatorsError::NotPositiveDefinite { .. }
                    | OperatorsError::Singular { .. }
                    | OperatorsError::NoConvergence { .. }
                    | OperatorsError::Resource(_)
            )
        {
            return Kind::Numerical;
        }
        if let Some(g) = err.downcast_ref::<GeodesicsError>()
            && matches!(g, GeodesicsError::Unreachable)
        {
            return Kind::Numerical;
        }
        if let Some(p) = err.downcast_ref::<ParameterizationError>()
            && matches!(p, ParameterizationError::NoConvergence(_))
        {
            return Kind::Numerical;
        }
        if let Some(r) = err.downcast_ref::<ReconstructionError>()
            && matches!(r, ReconstructionError::NoSurface)
        {
            return Kind::Numerical;
        }
        if let Some(m) = err.downcast_ref::<MeshError>()
            && matches!(m, MeshError::Io { .. })
        {
            return Kind::Os;
        }
        cur = err.source();
    }
    Kind::Input
}

/// The message with its chain of causes (`a: b: c`), skipping causes the message already
/// contains.
fn message(e: &(dyn Error + 'static)) -> String {
    let mut msg = e.to_string();
    let mut cur = e.source();
    while let Some(err) = cur {
        let s = err.to_string();
        if !msg.contains(&s) {
            msg.push_str(": ");
            msg.push_str(&s);
        }
        cur = err.source();
    }
    msg
}

/// Converts any Meridian error into the Python exception of its kind.
pub fn to_py<E: Error + 'static>(e: E) -> PyErr {
    let msg = message(&e);
    match kind_of(&e) {
        Kind::Input => PyValueError::new_err(msg),
        Kind::Numerical => PyRuntimeError::new_err(msg),
        Kind::Os => PyOSError::new_err(msg),
    }
}

/// Issues a Python `UserWarning` (what a computation changed on the way, e.g. a lowered depth).
pub fn warn(py: pyo3::Python<'_>, message: &str) -> pyo3::PyResult<()> {
    let category = py.get_type::<pyo3::exceptions::PyUserWarning>();
    // A C string cannot hold NUL: show it as U+2400 rather than lose the whole message.
    let text = std::ffi::CString::new(message.replace('\0', "\u{2400}"))
        .unwrap_or_else(|_| c"a warning whose text could not be shown".to_owned());
    pyo3::PyErr::warn(py, &category, &text, 1)
}
