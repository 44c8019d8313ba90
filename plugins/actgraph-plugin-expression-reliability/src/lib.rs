//! The `expression` reliability model: a formula in `d` (m) and `theta`
//! (rad; `theta_deg` in degrees), like the `action_model` string of Fig. 4.12,
//! with named constants, parsed by `exmex`.
//!
//! Params: `{"expression": "a*d/b*exp(1-d/b)*(1-0.0036*abs(theta_deg))",
//! "constants": {"a": 0.46, "b": 1.1}}`. Operators: `+ - * / ^` (and `**`,
//! SymPy's power, read as `^`), `exp`, `log` / `ln` (natural), `sqrt`, `abs`,
//! trigonometric functions, `pi`. Values are clipped to `[0, 1]`.
//!
//! A bad expression (syntax, an unknown name, a value that is not finite for
//! `0 <= d <= 10 m`, `0 <= theta <= pi`) is an error when the model is made,
//! naming the field, never a panic. The constants are the fit parameters.
//!
//! Registered with inventory under the name `expression`; a binary that
//! wants it must link this crate (`use actgraph_plugin_expression_reliability as _;`).

use actgraph_hri::model::check_known_params;
use actgraph_hri::{ModelError, ModelRegistration, Parameter, ReliabilityModel};
use exmex::{Express, FlatEx};
use std::collections::BTreeMap;

/// The registered name.
pub const NAME: &str = "expression";

/// Where each variable of the parsed formula comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Var {
    D,
    Theta,
    ThetaDeg,
    Pi,
    Constant(usize),
}

/// A formula model.
#[derive(Debug, Clone)]
pub struct ExpressionReliability {
    source: String,
    expr: FlatEx<f64>,
    vars: Vec<Var>,
    constants: Vec<(String, f64)>,
    uses_angle: bool,
}

impl ExpressionReliability {
    /// Parses and checks a formula with its constants.
    pub fn new(expression: &str, constants: &BTreeMap<String, f64>) -> Result<Self, ModelError> {
        let text = expression.replace("**", "^");
        if text.trim().is_empty() {
            return Err(ModelError::new("expression", "is empty"));
        }
        let expr = exmex::parse::<f64>(&text)
            .map_err(|e| ModelError::new("expression", format!("cannot parse '{expression}': {e}")))?;
        let constants: Vec<(String, f64)> = constants.iter().map(|(k, v)| (k.clone(), *v)).collect();
        for (k, v) in &constants {
            if !v.is_finite() {
                return Err(ModelError::new(format!("constants.{k}"), "must be a finite number"));
            }
            if matches!(k.as_str(), "d" | "theta" | "theta_deg") {
                return Err(ModelError::new(format!("constants.{k}"), "is a variable name, not a constant"));
            }
        }
        let mut vars = Vec::new();
        for name in expr.var_names() {
            vars.push(match name.as_str() {
                "d" => Var::D,
                "theta" => Var::Theta,
                "theta_deg" => Var::ThetaDeg,
                n => match constants.iter().position(|(k, _)| k == n) {
                    Some(i) => Var::Constant(i),
                    None if n == "pi" => Var::Pi,
                    None => {
                        return Err(ModelError::new(
                            "expression",
                            format!(
                                "unknown name '{n}' in '{expression}' (variables: d, theta, theta_deg; constants: {})",
                                if constants.is_empty() {
                                    "none".to_string()
                                } else {
                                    constants.iter().map(|(k, _)| k.as_str()).collect::<Vec<_>>().join(", ")
                                }
                            ),
                        ));
                    }
                },
            });
        }
        let uses_angle = vars.iter().any(|v| matches!(v, Var::Theta | Var::ThetaDeg));
        let m = Self { source: expression.to_string(), expr, vars, constants, uses_angle };
        m.probe()?;
        Ok(m)
    }

    /// From a params object `{"expression": ..., "constants": {...}}`.
    pub fn from_params(p: &serde_json::Value) -> Result<Self, ModelError> {
        check_known_params(p, &["expression", "constants"])?;
        let expression = match p.get("expression") {
            Some(serde_json::Value::String(s)) => s.clone(),
            Some(v) => return Err(ModelError::new("expression", format!("expected a string, got {v}"))),
            None => return Err(ModelError::new("expression", "missing (a formula in d and theta)")),
        };
        let mut constants = BTreeMap::new();
        match p.get("constants") {
            None | Some(serde_json::Value::Null) => {}
            Some(serde_json::Value::Object(m)) => {
                for (k, v) in m {
                    let x = v.as_f64().ok_or_else(|| {
                        ModelError::new(format!("constants.{k}"), format!("expected a number, got {v}"))
                    })?;
                    constants.insert(k.clone(), x);
                }
            }
            Some(v) => return Err(ModelError::new("constants", format!("expected an object, got {v}"))),
        }
        Self::new(&expression, &constants)
    }

    /// The formula as written.
    pub fn source(&self) -> &str {
        &self.source
    }

    fn raw(&self, d: f64, theta: f64) -> Result<f64, String> {
        let vals: Vec<f64> = self
            .vars
            .iter()
            .map(|v| match v {
                Var::D => d,
                Var::Theta => theta,
                Var::ThetaDeg => theta.to_degrees(),
                Var::Pi => std::f64::consts::PI,
                Var::Constant(i) => self.constants[*i].1,
            })
            .collect();
        self.expr.eval(&vals).map_err(|e| e.to_string())
    }

    fn probe(&self) -> Result<(), ModelError> {
        for i in 0..=40 {
            for k in 0..=12 {
                let (d, th) = (i as f64 * 0.25, k as f64 / 12.0 * std::f64::consts::PI);
                match self.raw(d, th) {
                    Ok(v) if v.is_finite() => {}
                    Ok(v) => {
                        return Err(ModelError::new(
                            "expression",
                            format!("'{}' is {v} at d = {d}, theta = {th:.3}", self.source),
                        ));
                    }
                    Err(e) => return Err(ModelError::new("expression", format!("cannot evaluate: {e}"))),
                }
            }
        }
        Ok(())
    }
}

impl ReliabilityModel for ExpressionReliability {
    fn name(&self) -> &str {
        NAME
    }
    fn evaluate(&self, d: f64, phi: f64) -> f64 {
        match self.raw(d, phi.abs()) {
            Ok(v) if v.is_finite() => v.clamp(0.0, 1.0),
            _ => 0.0,
        }
    }
    fn uses_angle(&self) -> bool {
        self.uses_angle
    }
    fn parameters(&self) -> Vec<Parameter> {
        self.constants.iter().map(|(k, v)| Parameter::new(k.clone(), *v)).collect()
    }
    fn with_parameters(&self, v: &[f64]) -> Result<Box<dyn ReliabilityModel>, ModelError> {
        if v.len() != self.constants.len() {
            return Err(ModelError::new(
                "",
                format!("expected {} parameters, got {}", self.constants.len(), v.len()),
            ));
        }
        let mut m = self.clone();
        for (c, x) in m.constants.iter_mut().zip(v) {
            c.1 = *x;
        }
        Ok(Box::new(m))
    }
}

fn construct(p: &serde_json::Value) -> Result<Box<dyn ReliabilityModel>, ModelError> {
    Ok(Box::new(ExpressionReliability::from_params(p)?))
}

actgraph_hri::inventory::submit! {
    ModelRegistration::new(NAME, "a formula in d and theta with named constants (Fig. 4.12 action_model)", construct)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn consts(v: &[(&str, f64)]) -> BTreeMap<String, f64> {
        v.iter().map(|(k, x)| (k.to_string(), *x)).collect()
    }

    #[test]
    fn evaluates_the_image_model_as_a_formula() {
        let m = ExpressionReliability::new(
            "a*(d/b)*exp(1-d/b)*(1-0.0036*abs(theta_deg))",
            &consts(&[("a", 0.46), ("b", 1.1)]),
        )
        .unwrap();
        assert!((m.evaluate(1.1, 0.0) - 0.46).abs() < 1e-12);
        assert!((m.evaluate(1.1, std::f64::consts::FRAC_PI_2) - 0.46 * (1.0 - 0.324)).abs() < 1e-12);
        assert!(m.uses_angle());
        assert_eq!(m.parameters().len(), 2);
        let m2 = m.with_parameters(&[0.5, 1.1]).unwrap();
        assert!((m2.evaluate(1.1, 0.0) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn sympy_power_and_log_are_read() {
        let m = ExpressionReliability::new("1/(1+d**2) + 0*log(1+d)", &BTreeMap::new()).unwrap();
        assert!((m.evaluate(1.0, 0.0) - 0.5).abs() < 1e-12);
        assert!(!m.uses_angle());
    }

    #[test]
    fn bad_expressions_are_errors_not_panics() {
        let e = ExpressionReliability::new("d*(1-", &BTreeMap::new()).unwrap_err();
        assert_eq!(e.field, "expression");
        let e = ExpressionReliability::new("k*d", &BTreeMap::new()).unwrap_err();
        assert!(e.message.contains("unknown name 'k'"), "{e}");
        // The dissertation's OCR'd string: log(0) at d = 0 is not finite.
        let e = ExpressionReliability::new("(log(0.00109*d)/0.0316*d+1.94)/(1+0.485*d**2)", &BTreeMap::new())
            .unwrap_err();
        assert!(e.message.contains("at d = 0"), "{e}");
        let e = ExpressionReliability::from_params(&serde_json::json!({"constants": {}})).unwrap_err();
        assert_eq!(e.field, "expression");
        let e = ExpressionReliability::from_params(
            &serde_json::json!({"expression": "a*d", "constants": {"a": "x"}}),
        )
        .unwrap_err();
        assert_eq!(e.field, "constants.a");
        assert!(ExpressionReliability::new("", &BTreeMap::new()).is_err());
    }
}
