//! `actgraph fit-model`: least-squares fit of a reliability model's
//! constants to measured `d, phi_deg, reliability` rows.

use crate::cli::exit::CliError;
use actgraph_hri::fit::{fit, read_csv};
use serde::Serialize;
use std::path::Path;

#[derive(Serialize)]
struct FitReport {
    model: String,
    rows: usize,
    constants: Vec<actgraph_hri::Parameter>,
    initial: Vec<actgraph_hri::Parameter>,
    rms_residual: f64,
    sum_squared_residual: f64,
    iterations: usize,
}

pub(crate) fn run(
    planner: &crate::Planner,
    csv: &Path,
    model: &str,
    params: Option<&str>,
    json: bool,
    png: Option<&Path>,
) -> Result<i32, CliError> {
    let data = read_csv(csv).map_err(|e| CliError::BadInput(e.to_string()))?;
    let params: serde_json::Value = match params {
        None => serde_json::Value::Object(Default::default()),
        Some(s) => serde_json::from_str(s)
            .map_err(|e| CliError::BadInput(format!("--params: not a JSON object: {e}")))?,
    };
    let start = planner
        .plugins()
        .models
        .create(model, &params)
        .map_err(|e| CliError::BadInput(format!("--model {model}: {}: {}", e.field, e.message)))?;
    let result =
        fit(start.as_ref(), &data, 200).map_err(|e| CliError::BadInput(format!("{}: {e}", csv.display())))?;
    if let Some(file) = png {
        let svg = super::figures::fit_svg(model, &data, result.model.as_ref(), result.rms);
        super::figures::write(file, &svg, true)?;
    }
    let report = FitReport {
        model: model.to_string(),
        rows: data.len(),
        constants: result.model.parameters(),
        initial: start.parameters(),
        rms_residual: result.rms,
        sum_squared_residual: result.sse,
        iterations: result.iterations,
    };
    if json {
        crate::cli::output::emit_json(&report);
    } else {
        use std::fmt::Write as _;
        let mut o =
            format!("model {} fitted to {} rows in {} iterations\n", model, data.len(), result.iterations);
        for p in &report.constants {
            let _ = writeln!(o, "  {} = {:.6}", p.name, p.value);
        }
        let _ = writeln!(o, "rms residual {:.6} (sum of squares {:.6})", result.rms, result.sse);
        crate::cli::output::emit(&o);
    }
    Ok(0)
}
