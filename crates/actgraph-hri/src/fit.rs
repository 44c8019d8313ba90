//! Least-squares fitting of a model's constants to measured
//! `(d, phi, reliability)` rows: Levenberg-Marquardt with a forward-difference
//! Jacobian; each step solves the damped linear least-squares problem with
//! faer's QR.

use crate::{ModelError, ReliabilityModel};
use faer::Mat;
use faer::linalg::solvers::SolveLstsq;
use std::path::Path;

/// One measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Distance (m).
    pub d: f64,
    /// Angle (rad).
    pub phi: f64,
    /// Measured reliability.
    pub r: f64,
}

/// The result of a fit.
#[derive(Debug)]
pub struct FitResult {
    /// The fitted model.
    pub model: Box<dyn ReliabilityModel>,
    /// Root-mean-square residual.
    pub rms: f64,
    /// Sum of squared residuals.
    pub sse: f64,
    /// Iterations done.
    pub iterations: usize,
}

/// Why fitting failed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FitError {
    /// The model has no constants.
    #[error("model '{0}' has no constants to fit")]
    NoParameters(String),
    /// Fewer rows than constants.
    #[error("{rows} rows are too few for {params} constants")]
    TooFewRows {
        /// Rows given.
        rows: usize,
        /// Constants.
        params: usize,
    },
    /// The model rejected a parameter vector.
    #[error("model: {0}")]
    Model(#[from] ModelError),
}

fn sse(model: &dyn ReliabilityModel, data: &[Sample]) -> f64 {
    data.iter().map(|s| (model.evaluate(s.d, s.phi) - s.r).powi(2)).sum()
}

/// Fits the model's constants, starting from its current values.
pub fn fit(
    model: &dyn ReliabilityModel,
    data: &[Sample],
    max_iterations: usize,
) -> Result<FitResult, FitError> {
    let mut p: Vec<f64> = model.parameters().iter().map(|q| q.value).collect();
    let m = p.len();
    if m == 0 {
        return Err(FitError::NoParameters(model.name().to_string()));
    }
    if data.len() < m {
        return Err(FitError::TooFewRows { rows: data.len(), params: m });
    }
    let n = data.len();
    let mut cur = model.with_parameters(&p)?;
    let mut cost = sse(cur.as_ref(), data);
    let mut lambda: f64 = 1e-3;
    let mut it = 0;
    while it < max_iterations {
        it += 1;
        let resid: Vec<f64> = data.iter().map(|s| s.r - cur.evaluate(s.d, s.phi)).collect();
        // Forward-difference Jacobian of the model values.
        let mut jac = Mat::<f64>::zeros(n + m, m);
        for j in 0..m {
            let h = 1e-6 * p[j].abs().max(1e-3);
            let mut q = p.clone();
            q[j] += h;
            let mj = cur.with_parameters(&q)?;
            for (i, s) in data.iter().enumerate() {
                jac[(i, j)] = (mj.evaluate(s.d, s.phi) - cur.evaluate(s.d, s.phi)) / h;
            }
        }
        let mut improved = false;
        for _ in 0..20 {
            // Damped problem: [J; sqrt(lambda) D] delta = [r; 0].
            let mut a = jac.clone();
            for j in 0..m {
                let col: f64 = (0..n).map(|i| jac[(i, j)].powi(2)).sum::<f64>().sqrt().max(1e-12);
                a[(n + j, j)] = lambda.sqrt() * col;
            }
            let mut b = Mat::<f64>::zeros(n + m, 1);
            for (i, r) in resid.iter().enumerate() {
                b[(i, 0)] = *r;
            }
            let delta = a.qr().solve_lstsq(&b);
            let q: Vec<f64> = (0..m).map(|j| p[j] + delta[(j, 0)]).collect();
            if q.iter().all(|v| v.is_finite())
                && let Ok(cand) = model.with_parameters(&q)
            {
                let c = sse(cand.as_ref(), data);
                if c.is_finite() && c < cost {
                    let rel = (cost - c) / cost.max(1e-300);
                    p = q;
                    cur = cand;
                    cost = c;
                    lambda = (lambda * 0.3).max(1e-12);
                    improved = rel > 1e-12;
                    break;
                }
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    Ok(FitResult { model: cur, rms: (cost / n as f64).sqrt(), sse: cost, iterations: it })
}

/// A bad measurement file: the line (0: the file as a whole) and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct CsvError {
    /// 1-based line number, 0 for the whole file.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// Reads measurement rows `d,phi_deg,reliability` (a header line is allowed;
/// `#` starts a comment). Errors name the file and the line.
pub fn read_csv(path: &Path) -> Result<Vec<Sample>, crate::HriError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| crate::HriError::new(path, "", format!("cannot read: {e}")))?;
    parse_csv(&text).map_err(|e| {
        let field = if e.line == 0 { String::new() } else { format!("line {}", e.line) };
        crate::HriError::new(path, field, e.message)
    })
}

/// Parses measurement rows (see [`read_csv`]).
pub fn parse_csv(text: &str) -> Result<Vec<Sample>, CsvError> {
    let bad = |line: usize, message: String| CsvError { line, message };
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let nums: Result<Vec<f64>, _> = cells.iter().map(|c| c.parse::<f64>()).collect();
        match nums {
            Err(_) if out.is_empty() && i == 0 => continue, // header
            Err(_) => return Err(bad(i + 1, "expected numbers d,phi_deg,reliability".into())),
            Ok(v) if v.len() != 3 => {
                return Err(bad(i + 1, format!("expected 3 columns d,phi_deg,reliability, got {}", v.len())));
            }
            Ok(v) if v.iter().any(|x| !x.is_finite()) => {
                return Err(bad(i + 1, "non-finite number".into()));
            }
            Ok(v) => out.push(Sample { d: v[0], phi: v[1].abs().to_radians(), r: v[2] }),
        }
    }
    if out.is_empty() {
        return Err(bad(0, "no measurement rows".into()));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Parameter;

    #[derive(Debug, Clone)]
    struct Logistic(f64, f64);
    impl ReliabilityModel for Logistic {
        fn name(&self) -> &str {
            "logistic"
        }
        fn evaluate(&self, d: f64, _: f64) -> f64 {
            1.0 / (1.0 + (self.1 * (d - self.0)).exp())
        }
        fn parameters(&self) -> Vec<Parameter> {
            vec![Parameter::new("d_half", self.0), Parameter::new("slope", self.1)]
        }
        fn with_parameters(&self, v: &[f64]) -> Result<Box<dyn ReliabilityModel>, ModelError> {
            Ok(Box::new(Logistic(v[0], v[1])))
        }
    }

    #[test]
    fn recovers_known_constants() {
        let truth = Logistic(5.8, 1.2);
        let data: Vec<Sample> = (0..17)
            .map(|i| {
                let d = 0.2 + 0.3 * i as f64;
                Sample { d, phi: 0.0, r: truth.evaluate(d, 0.0) }
            })
            .collect();
        let f = fit(&Logistic(3.0, 0.5), &data, 200).unwrap();
        let p = f.model.parameters();
        assert!((p[0].value - 5.8).abs() < 1e-4 && (p[1].value - 1.2).abs() < 1e-4, "{p:?}");
        assert!(f.rms < 1e-6);
    }

    #[test]
    fn csv_errors_name_the_line() {
        assert_eq!(parse_csv("d,phi,r\n1,0,0.5\n").unwrap().len(), 1);
        assert!(parse_csv("1,0,0.5\n2,x,0.3\n").unwrap_err().line == 2);
        assert!(parse_csv("1,0\n").unwrap_err().message.contains("3 columns"));
        assert!(parse_csv("").is_err());
        assert!(fit(&Logistic(1.0, 1.0), &parse_csv("1,0,0.5").unwrap(), 10).is_err());
    }
}
