//! corral's Python module `corral._corral`: environments stepped in Rust and logs read into columns. The Python package `corral` wraps it as PettingZoo and Gymnasium APIs.

mod core_env;
mod episode;
mod external_controller;
mod log_arrays;
mod observation_layout;

use numpy::IntoPyArray;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The log at `path` as {table: {column: numpy array or list of str}}.
#[pyfunction]
fn read_log_columns<'py>(py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyDict>> {
    let tables = py
        .detach(|| log_arrays::read_tables(std::path::Path::new(path)))
        .map_err(PyValueError::new_err)?;
    let out = PyDict::new(py);
    for (name, table) in tables {
        let columns = PyDict::new(py);
        for (column, values) in table {
            match values {
                log_arrays::Column::Number(v) => columns.set_item(column, v.into_pyarray(py))?,
                log_arrays::Column::Text(v) => columns.set_item(column, v)?,
            }
        }
        out.set_item(name, columns)?;
    }
    Ok(out)
}

#[pymodule]
fn _corral(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<core_env::CoreEnv>()?;
    module.add_class::<core_env::CoreVectorEnv>()?;
    module.add_function(wrap_pyfunction!(read_log_columns, module)?)?;
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
