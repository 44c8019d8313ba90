//! Action models (Fig. 4.12's `action_model`, Section 4.6): the expected
//! reliability `r(d, theta)` of an action executed at a robot position,
//! as a function of the planar distance `d` (m) from the target person to
//! the robot and the angle `theta` (rad, in `(-pi, pi]`) between the
//! person's facing and the direction from the person to the robot
//! (positive when the robot is at the person's left).
//!
//! Two forms, both with a stated valid range checked at load time:
//!
//! * an **expression** in `d` and `theta` (`θ` is read as `theta`), with
//!   optional named constants; parsed by `exmex` (`+ - * / ^`, SymPy's `**`,
//!   `exp`, `log`/`ln`, `sqrt`, `abs`, trigonometric functions, `pi`);
//! * a **registered** reliability model by name with parameters (the hri
//!   crate's registry: `image`, `voice`, `expression`). This crate must not
//!   know hri, so such a model is resolved by the caller
//!   ([`ActionModel::resolve`]; the facade does it when a scene is loaded)
//!   and checked over its range there with [`ActionModel::check_range`].
//!
//! At load time an expression is parsed, its names are checked (only `d`,
//! `theta`/`θ`, `pi` and the constants) and it is sampled over its valid
//! range: a value that is not finite (a division by zero, `log(0)`) or
//! outside `[0, 1]` is an error naming the field. Outside the valid range
//! the model gives 0 (it says nothing there, so the action is not expected
//! to succeed).

use actgraph_geometry::{Point, Pose2};
use exmex::{Express, FlatEx};
use std::collections::BTreeMap;
use std::fmt;
use std::sync::Arc;

/// Samples per axis of the load-time check over the valid range.
const CHECK_SAMPLES_D: usize = 61;
/// Samples of `theta` in the load-time check.
const CHECK_SAMPLES_THETA: usize = 37;

/// The default valid distance range, metres.
pub const DEFAULT_D_RANGE: [f64; 2] = [0.0, 5.0];
/// The default valid angle range, radians.
pub const DEFAULT_THETA_RANGE: [f64; 2] = [-std::f64::consts::PI, std::f64::consts::PI];
/// Largest group radius, metres (as large as the largest action distance).
pub const MAX_GROUP_RADIUS: f64 = crate::ranges::MAX_ACTION_DISTANCE;

/// A reliability function `r(d, theta)` in `[0, 1]` (a resolved registered model).
pub trait Reliability: Send + Sync + fmt::Debug {
    /// The expected reliability at distance `d` (m) and angle `theta` (rad).
    fn reliability(&self, d: f64, theta: f64) -> f64;
}

/// Where an action model is valid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelRange {
    /// `[min, max]` of `d`, metres.
    pub d: [f64; 2],
    /// `[min, max]` of `theta`, radians.
    pub theta: [f64; 2],
}

impl Default for ModelRange {
    fn default() -> Self {
        Self { d: DEFAULT_D_RANGE, theta: DEFAULT_THETA_RANGE }
    }
}

impl ModelRange {
    /// Whether `(d, theta)` lies in the range.
    pub fn contains(&self, d: f64, theta: f64) -> bool {
        d >= self.d[0] && d <= self.d[1] && theta >= self.theta[0] && theta <= self.theta[1]
    }
}

/// A parsed expression with its constants.
#[derive(Clone)]
pub struct Expression {
    source: String,
    /// Boxed: a parsed expression is some 19 kB inline.
    expr: Box<FlatEx<f64>>,
    /// Where each variable of `expr` comes from.
    vars: Vec<Var>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Var {
    D,
    Theta,
    Value(f64),
}

impl fmt::Debug for Expression {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Expression").field("source", &self.source).finish()
    }
}

impl PartialEq for Expression {
    fn eq(&self, other: &Self) -> bool {
        self.source == other.source && self.vars == other.vars
    }
}

impl Expression {
    /// Parses `source` with these constants; the error is the message for
    /// the field and the sub-field it concerns (`""` or `.constants.k`).
    pub fn parse(source: &str, constants: &BTreeMap<String, f64>) -> Result<Self, (String, String)> {
        let text = source.replace("**", "^").replace('θ', "theta");
        if text.trim().is_empty() {
            return Err((String::new(), "is empty (an expression in d and theta)".into()));
        }
        for (k, v) in constants {
            if !v.is_finite() {
                return Err((format!(".constants.{k}"), format!("must be a finite number, got {v}")));
            }
            if matches!(k.as_str(), "d" | "theta" | "pi") {
                return Err((format!(".constants.{k}"), "is a variable name, not a constant".into()));
            }
        }
        let expr = exmex::parse::<f64>(&text)
            .map_err(|e| (String::new(), format!("cannot parse '{source}': {e}")))?;
        let mut vars = Vec::new();
        for name in expr.var_names() {
            vars.push(match name.as_str() {
                "d" => Var::D,
                "theta" => Var::Theta,
                n => match constants.get(n) {
                    Some(v) => Var::Value(*v),
                    None if n == "pi" => Var::Value(std::f64::consts::PI),
                    None => {
                        let known: Vec<&str> = constants.keys().map(String::as_str).collect();
                        return Err((
                            String::new(),
                            format!(
                                "unknown variable '{n}' in '{source}' (variables: d, theta; constants: {})",
                                if known.is_empty() { "none".to_string() } else { known.join(", ") }
                            ),
                        ));
                    }
                },
            });
        }
        Ok(Self { source: source.to_string(), expr: Box::new(expr), vars })
    }

    /// The expression as written.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The raw value at `(d, theta)` (not clipped; may be non-finite).
    pub fn eval(&self, d: f64, theta: f64) -> f64 {
        let value = |v: &Var| match v {
            Var::D => d,
            Var::Theta => theta,
            Var::Value(x) => *x,
        };
        // a field evaluates this for every cell: no allocation for the
        // usual handful of variables
        const ON_STACK: usize = 8;
        if self.vars.len() <= ON_STACK {
            let mut vals = [0.0; ON_STACK];
            for (slot, v) in vals.iter_mut().zip(&self.vars) {
                *slot = value(v);
            }
            self.expr.eval(&vals[..self.vars.len()]).unwrap_or(f64::NAN)
        } else {
            let vals: Vec<f64> = self.vars.iter().map(value).collect();
            self.expr.eval(&vals).unwrap_or(f64::NAN)
        }
    }
}

/// The two forms of an action model.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelForm {
    /// An expression in `d` and `theta`.
    Expression(Expression),
    /// A registered reliability model by name with its `params` object.
    Registered {
        /// The registered name (`image`).
        model: String,
        /// Its parameters.
        params: serde_json::Value,
    },
}

/// An action model: its form, valid range and the people it concerns.
#[derive(Clone)]
pub struct ActionModel {
    /// The expression or the registered model.
    pub form: ModelForm,
    /// Where it is valid.
    pub range: ModelRange,
    /// People of the target's label within this distance (m, centre to
    /// centre) of the target form its group: the field and the reliability
    /// are over the group (eq. 4.11); 0 = the target alone.
    pub group_radius: f64,
    resolved: Option<Arc<dyn Reliability>>,
}

impl fmt::Debug for ActionModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ActionModel")
            .field("form", &self.form)
            .field("range", &self.range)
            .field("group_radius", &self.group_radius)
            .field("resolved", &self.resolved.is_some())
            .finish()
    }
}

impl PartialEq for ActionModel {
    fn eq(&self, other: &Self) -> bool {
        self.form == other.form && self.range == other.range && self.group_radius == other.group_radius
    }
}

/// The keys an action model object may have.
const KEYS: [&str; 6] = ["expression", "constants", "model", "params", "range", "group_radius"];

impl ActionModel {
    /// An expression model over a range (for code; files go through
    /// [`ActionModel::from_value`]).
    pub fn expression(source: &str, range: ModelRange) -> Result<Self, (String, String)> {
        let m = Self {
            form: ModelForm::Expression(Expression::parse(source, &BTreeMap::new())?),
            range,
            group_radius: 0.0,
            resolved: None,
        };
        m.check_range().map_err(|e| (String::new(), e))?;
        Ok(m)
    }

    /// Reads and checks an `action_model` value: a string (an expression
    /// over the default range) or an object with `expression` (and
    /// `constants`) or `model` (and `params`), and optional `range`
    /// `{"d": [min, max], "theta": [min, max]}` and `group_radius`. The
    /// error is `(sub-field, message)`, the sub-field to append to the
    /// record's `action_model` field.
    pub fn from_value(v: &serde_json::Value) -> Result<Self, (String, String)> {
        use serde_json::Value;
        let err = |f: &str, m: String| Err((f.to_string(), m));
        let obj = match v {
            Value::String(s) => return Self::expression(s, ModelRange::default()),
            Value::Object(o) => o,
            other => {
                return err("", format!("expected an expression string or an object, got {other}"));
            }
        };
        for k in obj.keys() {
            if !KEYS.contains(&k.as_str()) {
                return err(&format!(".{k}"), format!("unknown key, expected one of {}", KEYS.join(", ")));
            }
        }
        let range = match obj.get("range") {
            None => ModelRange::default(),
            Some(r) => parse_range(r)?,
        };
        let group_radius = match obj.get("group_radius") {
            None => 0.0,
            Some(g) => match g.as_f64() {
                Some(x) if x.is_finite() && (0.0..=MAX_GROUP_RADIUS).contains(&x) => x,
                _ => {
                    return err(
                        ".group_radius",
                        format!("must be a finite number in [0, {MAX_GROUP_RADIUS}] m, got {g}"),
                    );
                }
            },
        };
        let form = match (obj.get("expression"), obj.get("model")) {
            (Some(_), Some(_)) => {
                return err("", "give either 'expression' or 'model', not both".into());
            }
            (None, None) => {
                return err(
                    "",
                    "needs 'expression' (a formula in d and theta) or 'model' (a registered name)".into(),
                );
            }
            (Some(e), None) => {
                if obj.contains_key("params") {
                    return err(".params", "belongs to 'model'; an expression takes 'constants'".into());
                }
                let Value::String(s) = e else {
                    return err(".expression", format!("expected a string, got {e}"));
                };
                let mut constants = BTreeMap::new();
                match obj.get("constants") {
                    None | Some(Value::Null) => {}
                    Some(Value::Object(m)) => {
                        for (k, x) in m {
                            let Some(x) = x.as_f64() else {
                                return err(
                                    &format!(".constants.{k}"),
                                    format!("expected a number, got {x}"),
                                );
                            };
                            constants.insert(k.clone(), x);
                        }
                    }
                    Some(c) => return err(".constants", format!("expected an object, got {c}")),
                }
                let e = Expression::parse(s, &constants)
                    .map_err(|(f, m)| (if f.is_empty() { ".expression".into() } else { f }, m))?;
                ModelForm::Expression(e)
            }
            (None, Some(m)) => {
                if obj.contains_key("constants") {
                    return err(
                        ".constants",
                        "belongs to 'expression'; a registered model takes 'params'".into(),
                    );
                }
                let Value::String(name) = m else {
                    return err(".model", format!("expected a registered model name, got {m}"));
                };
                if name.trim().is_empty() {
                    return err(".model", "must not be empty".into());
                }
                let params = obj.get("params").cloned().unwrap_or(Value::Object(Default::default()));
                ModelForm::Registered { model: name.clone(), params }
            }
        };
        let m = Self { form, range, group_radius, resolved: None };
        if matches!(m.form, ModelForm::Expression(_)) {
            let f = if obj.contains_key("expression") { ".expression" } else { "" };
            m.check_range().map_err(|e| (f.to_string(), e))?;
        }
        Ok(m)
    }

    /// Whether the model can be evaluated (an expression, or a registered
    /// model that was resolved).
    pub fn is_resolved(&self) -> bool {
        matches!(self.form, ModelForm::Expression(_)) || self.resolved.is_some()
    }

    /// Sets the function of a registered model (made by the caller from
    /// its registry); check it with [`ActionModel::check_range`].
    pub fn resolve(&mut self, f: Arc<dyn Reliability>) {
        self.resolved = Some(f);
    }

    /// The raw value at `(d, theta)`, or None for an unresolved registered model.
    fn raw(&self, d: f64, theta: f64) -> Option<f64> {
        match &self.form {
            ModelForm::Expression(e) => Some(e.eval(d, theta)),
            ModelForm::Registered { .. } => self.resolved.as_ref().map(|f| f.reliability(d, theta)),
        }
    }

    /// Samples the model over its valid range: the message when a value
    /// is not finite (a division by zero) or outside `[0, 1]`, or when a
    /// registered model is not resolved.
    pub fn check_range(&self) -> Result<(), String> {
        let ModelRange { d: [d0, d1], theta: [t0, t1] } = self.range;
        for i in 0..CHECK_SAMPLES_D {
            let d = d0 + (d1 - d0) * i as f64 / (CHECK_SAMPLES_D - 1) as f64;
            for k in 0..CHECK_SAMPLES_THETA {
                let t = t0 + (t1 - t0) * k as f64 / (CHECK_SAMPLES_THETA - 1) as f64;
                let Some(v) = self.raw(d, t) else {
                    return Err("the registered model is not resolved".into());
                };
                if !v.is_finite() {
                    return Err(format!(
                        "is {v} at d = {d:.3}, theta = {t:.3} (a division by zero or a value that is not defined there)"
                    ));
                }
                if !(0.0..=1.0).contains(&v) {
                    return Err(format!(
                        "is {v:.4} at d = {d:.3}, theta = {t:.3}: a reliability must be in [0, 1]"
                    ));
                }
            }
        }
        Ok(())
    }

    /// The expected reliability at `(d, theta)`: the model's value within
    /// its valid range (clipped into `[0, 1]`), 0 outside; None for an
    /// unresolved registered model.
    pub fn reliability(&self, d: f64, theta: f64) -> Option<f64> {
        if !self.range.contains(d, theta) {
            // not evaluated out there: most of a field's cells are
            return self.is_resolved().then_some(0.0);
        }
        self.raw(d, theta).map(|v| if v.is_finite() { v.clamp(0.0, 1.0) } else { 0.0 })
    }

    /// The expected reliability for a robot at `robot` and a person at
    /// `person` (position and facing): [`ActionModel::reliability`] of
    /// [`distance_and_angle`]. For the refinement's local model of `r`.
    pub fn reliability_at(&self, robot: &Point, person: &Pose2) -> Option<f64> {
        let (d, theta) = distance_and_angle(person, robot);
        self.reliability(d, theta)
    }

    /// The mean reliability over a group of people (eq. 4.11's mean; the
    /// target alone is a group of one). None for an empty group or an
    /// unresolved model.
    pub fn group_reliability(&self, robot: &Point, people: &[Pose2]) -> Option<f64> {
        if people.is_empty() {
            return None;
        }
        let mut sum = 0.0;
        for p in people {
            sum += self.reliability_at(robot, p)?;
        }
        Some(sum / people.len() as f64)
    }
}

/// The distance `d` and signed angle `theta` in `(-pi, pi]` from a person
/// (position and facing) to a robot position (positive: at the person's left).
pub fn distance_and_angle(person: &Pose2, robot: &Point) -> (f64, f64) {
    let v = robot - person.position();
    let d = v.norm();
    if d < 1e-12 {
        return (0.0, 0.0);
    }
    let (c, s) = (person.yaw.cos(), person.yaw.sin());
    let theta = (c * v.y - s * v.x).atan2(c * v.x + s * v.y);
    (d, theta)
}

fn parse_range(r: &serde_json::Value) -> Result<ModelRange, (String, String)> {
    let Some(o) = r.as_object() else {
        return Err((
            ".range".into(),
            format!("expected {{\"d\": [min, max], \"theta\": [min, max]}}, got {r}"),
        ));
    };
    let mut out = ModelRange::default();
    for (k, v) in o {
        let f = format!(".range.{k}");
        let pair = v.as_array().filter(|a| a.len() == 2).and_then(|a| Some([a[0].as_f64()?, a[1].as_f64()?]));
        let Some([lo, hi]) = pair else {
            return Err((f, format!("expected [min, max], got {v}")));
        };
        match k.as_str() {
            "d" => {
                let max = crate::ranges::MAX_ACTION_DISTANCE;
                if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo < hi && hi <= max) {
                    return Err((f, format!("must be [min, max] with 0 <= min < max <= {max} m, finite")));
                }
                out.d = [lo, hi];
            }
            "theta" => {
                let pi = std::f64::consts::PI + 1e-9;
                if !(lo.is_finite() && hi.is_finite() && lo >= -pi && lo < hi && hi <= pi) {
                    return Err((f, "must be [min, max] with -pi <= min < max <= pi (radians)".into()));
                }
                out.theta = [lo, hi];
            }
            _ => return Err((f, "unknown key, expected d or theta".into())),
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn field_of(v: serde_json::Value) -> String {
        ActionModel::from_value(&v).unwrap_err().0
    }

    #[test]
    fn an_expression_string_is_parsed_and_evaluated() {
        let m = ActionModel::from_value(&json!("0.9 - 0.1 * d")).unwrap();
        assert!((m.reliability(1.0, 0.0).unwrap() - 0.8).abs() < 1e-12);
        // outside the default range: 0
        assert_eq!(m.reliability(6.0, 0.0), Some(0.0));
        let m = ActionModel::from_value(&json!("0.5 + 0.1*cos(θ)")).unwrap();
        assert!((m.reliability(1.0, 0.0).unwrap() - 0.6).abs() < 1e-12);
    }

    #[test]
    fn unknown_variables_division_by_zero_and_out_of_range_values_are_refused() {
        let (f, msg) = ActionModel::from_value(&json!("0.5 * k")).unwrap_err();
        assert_eq!(f, "");
        assert!(msg.contains("unknown variable 'k'"), "{msg}");
        let (_, msg) = ActionModel::from_value(&json!("0.1 / d")).unwrap_err();
        assert!(msg.contains("inf") && msg.contains("division by zero"), "{msg}");
        let (_, msg) = ActionModel::from_value(&json!("0.5 * d")).unwrap_err();
        assert!(msg.contains("[0, 1]"), "{msg}");
        // within a range that keeps away from zero and from 2 m, the same expressions are fine
        let ok = json!({"expression": "0.1 / d", "range": {"d": [0.3, 3.0]}});
        assert!(ActionModel::from_value(&ok).is_ok());
        let ok = json!({"expression": "a * d", "constants": {"a": 0.5}, "range": {"d": [0.0, 2.0]}});
        assert!(ActionModel::from_value(&ok).is_ok());
        assert_eq!(field_of(json!({"expression": "0.5 * k"})), ".expression");
        assert_eq!(field_of(json!({"expression": "a", "constants": {"a": "x"}})), ".constants.a");
        assert_eq!(field_of(json!({"expression": "d*(1-"})), ".expression");
    }

    #[test]
    fn ranges_keys_and_forms_are_checked() {
        assert_eq!(field_of(json!({"expression": "0.5", "range": {"d": [2.0, 1.0]}})), ".range.d");
        assert_eq!(field_of(json!({"expression": "0.5", "range": {"theta": [-4.0, 1.0]}})), ".range.theta");
        assert_eq!(field_of(json!({"expression": "0.5", "range": {"x": [0, 1]}})), ".range.x");
        assert_eq!(field_of(json!({"expression": "0.5", "weight": 2})), ".weight");
        assert_eq!(field_of(json!({"expression": "0.5", "group_radius": -1})), ".group_radius");
        assert_eq!(field_of(json!({"expression": "0.5", "model": "image"})), "");
        assert_eq!(field_of(json!({"model": ""})), ".model");
        assert_eq!(field_of(json!(3)), "");
        let m = ActionModel::from_value(&json!({"model": "image", "params": {"peak": 0.46}})).unwrap();
        assert!(!m.is_resolved());
        assert_eq!(m.reliability(1.0, 0.0), None);
        assert!(m.check_range().is_err());
    }

    #[derive(Debug)]
    struct Half;
    impl Reliability for Half {
        fn reliability(&self, _d: f64, _theta: f64) -> f64 {
            0.5
        }
    }

    #[test]
    fn a_resolved_model_is_evaluated_and_checked() {
        let mut m = ActionModel::from_value(&json!({"model": "voice", "range": {"d": [0.2, 3.0]}})).unwrap();
        m.resolve(Arc::new(Half));
        assert!(m.check_range().is_ok());
        assert_eq!(m.reliability(1.0, 0.0), Some(0.5));
        assert_eq!(m.reliability(0.1, 0.0), Some(0.0));
    }

    #[test]
    fn theta_is_signed_and_zero_in_front_of_the_person() {
        let person = Pose2::new(1.0, 1.0, std::f64::consts::FRAC_PI_2);
        let (d, t) = distance_and_angle(&person, &Point::new(1.0, 2.5));
        assert!((d - 1.5).abs() < 1e-12 && t.abs() < 1e-12);
        let (_, t) = distance_and_angle(&person, &Point::new(0.0, 1.0));
        assert!((t - std::f64::consts::FRAC_PI_2).abs() < 1e-12, "left is positive: {t}");
        let m = ActionModel::from_value(&json!("0.5 - 0.1*abs(theta)")).unwrap();
        let g = m
            .group_reliability(
                &Point::new(1.0, 2.5),
                &[person, Pose2::new(1.0, 3.5, -std::f64::consts::FRAC_PI_2)],
            )
            .unwrap();
        assert!((g - 0.5).abs() < 1e-6, "{g}");
    }
}
