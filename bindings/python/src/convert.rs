//! Python objects to and from scene values (`serde_yaml_ng::Value`, which
//! holds NaN and infinities, so the scene loader, not this module, reports
//! a non-finite number with its field).

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_yaml_ng::{Mapping, Number, Value};

/// A Python value that is not JSON-like: the field path and what is wrong.
pub(crate) struct NotData(pub(crate) String, pub(crate) String);

fn join(path: &str, key: &str) -> String {
    if path.is_empty() { key.to_string() } else { format!("{path}.{key}") }
}

/// Converts dicts (string keys), lists, tuples, strings, numbers, booleans
/// and None (numpy scalars and arrays through their `tolist()`).
pub(crate) fn py_to_yaml(v: &Bound<'_, PyAny>) -> Result<Value, NotData> {
    to_value(v, "")
}

fn to_value(v: &Bound<'_, PyAny>, path: &str) -> Result<Value, NotData> {
    if v.is_none() {
        return Ok(Value::Null);
    }
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if v.is_instance_of::<PyInt>() {
        if let Ok(i) = v.extract::<i64>() {
            return Ok(Value::Number(Number::from(i)));
        }
        let f: f64 = v.extract().map_err(|e: PyErr| NotData(path.to_string(), e.to_string()))?;
        return Ok(Value::Number(Number::from(f)));
    }
    if v.is_instance_of::<PyFloat>() {
        let f: f64 = v.extract().map_err(|e: PyErr| NotData(path.to_string(), e.to_string()))?;
        return Ok(Value::Number(Number::from(f)));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(Value::String(s.to_string_lossy().into_owned()));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut m = Mapping::new();
        for (k, x) in d.iter() {
            let Ok(key) = k.extract::<String>() else {
                return Err(NotData(path.to_string(), format!("a key is not a string: {k}")));
            };
            let inner = to_value(&x, &join(path, &key))?;
            m.insert(Value::String(key), inner);
        }
        return Ok(Value::Mapping(m));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, x) in v.try_iter().map_err(|e| NotData(path.to_string(), e.to_string()))?.enumerate() {
            let x = x.map_err(|e| NotData(path.to_string(), e.to_string()))?;
            out.push(to_value(&x, &format!("{path}[{i}]"))?);
        }
        return Ok(Value::Sequence(out));
    }
    if v.hasattr("tolist").unwrap_or(false)
        && let Ok(l) = v.call_method0("tolist")
    {
        return to_value(&l, path);
    }
    let type_name = v.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".to_string());
    Err(NotData(
        path.to_string(),
        format!("a {type_name} is not scene data (dict, list, str, number, bool, None)"),
    ))
}

/// The Python value of a scene value (dicts, lists, str, int, float, bool, None).
pub(crate) fn yaml_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) if !n.is_f64() => i.into_pyobject(py)?.into_any(),
            (_, Some(f)) => PyFloat::new(py, f).into_any(),
            _ => py.None().into_bound(py),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Sequence(items) => {
            let l = PyList::empty(py);
            for x in items {
                l.append(yaml_to_py(py, x)?)?;
            }
            l.into_any()
        }
        Value::Mapping(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                let key = match k {
                    Value::String(s) => s.clone(),
                    other => serde_yaml_ng::to_string(other).unwrap_or_default().trim().to_string(),
                };
                d.set_item(key, yaml_to_py(py, x)?)?;
            }
            d.into_any()
        }
        Value::Tagged(t) => yaml_to_py(py, &t.value)?,
    })
}
