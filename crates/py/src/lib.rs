//! pyo3 bindings for bioavoid. Only this crate knows about Python: every function
//! checks its arguments, borrows numpy views, calls a core crate and maps errors.

use pyo3::prelude::*;

mod arrays;
mod cpg;
mod lgmd;
mod lstm;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    lgmd::register(m)?;
    lstm::register(m)?;
    cpg::register(m)?;
    Ok(())
}
