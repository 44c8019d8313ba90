//! The convex program of one SCP iteration and its Clarabel solve.
//!
//! Variables `(x, y, s)`. Linear rows `a . (x, y, s) <= b` go into a
//! nonnegative cone, the distance band's outer bound `|p - t| <= R` into a
//! second-order cone of dimension 3; the objective is
//! `1/2 v' P v + q' v` with `P = diag(2 rho, 2 rho, 0)`.

use super::RefineError;
use actgraph_geometry::Point;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Rows `a . (x, y, s) <= b` of the program.
#[derive(Debug, Clone, Default)]
pub(crate) struct Rows {
    pub(crate) a: Vec<[f64; 3]>,
    pub(crate) b: Vec<f64>,
}

impl Rows {
    pub(crate) fn push(&mut self, a: [f64; 3], b: f64) {
        self.a.push(a);
        self.b.push(b);
    }
}

/// The data handed to Clarabel.
pub(crate) struct Program {
    p: CscMatrix<f64>,
    q: Vec<f64>,
    a: CscMatrix<f64>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
}

/// How one solve ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Solve {
    /// Solved (to full or reduced accuracy): the position and the gain.
    Solved(Point, f64),
    /// The program has no feasible point (a primal infeasibility certificate).
    Infeasible,
    /// Clarabel stopped without a solution (iterations, numerics).
    Unsolved(SolverStatus),
}

impl Program {
    /// The program `min rho |p|^2 + q . (x, y, s)` over `rows` and
    /// `|p - target| <= radius`.
    pub(crate) fn new(rows: &Rows, target: &Point, radius: f64, rho: f64, q: [f64; 3]) -> Self {
        let p = CscMatrix::new(3, 3, vec![0, 1, 2, 2], vec![0, 1], vec![2.0 * rho, 2.0 * rho]);
        let k = rows.a.len();
        let (mut ri, mut ci, mut vals) = (Vec::new(), Vec::new(), Vec::new());
        for (i, r) in rows.a.iter().enumerate() {
            for (j, v) in r.iter().enumerate() {
                if *v != 0.0 {
                    ri.push(i);
                    ci.push(j);
                    vals.push(*v);
                }
            }
        }
        let mut b = rows.b.clone();
        // the cone (R, x - tx, y - ty): b - A v = (R, x - tx, y - ty)
        b.push(radius);
        ri.extend([k + 1, k + 2]);
        ci.extend([0, 1]);
        vals.extend([-1.0, -1.0]);
        b.extend([-target.x, -target.y]);
        let a = CscMatrix::new_from_triplets(k + 3, 3, ri, ci, vals);
        let cones = vec![SupportedConeT::NonnegativeConeT(k), SupportedConeT::SecondOrderConeT(3)];
        Self { p, q: q.to_vec(), a, b, cones }
    }

    /// Replaces the cones (tests force a set-up failure with this).
    #[cfg(test)]
    pub(crate) fn with_cones(mut self, cones: Vec<SupportedConeT<f64>>) -> Self {
        self.cones = cones;
        self
    }

    /// Solves the program. A set-up failure (settings, dimensions) is an
    /// error; infeasibility and an unfinished solve are outcomes.
    pub(crate) fn solve(&self) -> Result<Solve, RefineError> {
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .build()
            .map_err(|e| RefineError::Setup(format!("clarabel settings: {e}")))?;
        let mut solver = DefaultSolver::new(&self.p, &self.q, &self.a, &self.b, &self.cones, settings)
            .map_err(|e| RefineError::Setup(format!("clarabel set-up: {e}")))?;
        solver.solve();
        let x = &solver.solution.x;
        Ok(match solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => Solve::Solved(Point::new(x[0], x[1]), x[2]),
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Solve::Infeasible,
            other => Solve::Unsolved(other),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> Rows {
        let mut rows = Rows::default();
        rows.push([1.0, 0.0, 0.0], 1.0);
        rows.push([-1.0, 0.0, 0.0], 1.0);
        rows.push([0.0, 1.0, 0.0], 1.0);
        rows.push([0.0, -1.0, 0.0], 1.0);
        rows.push([0.0, 0.0, 1.0], 0.0);
        rows.push([0.0, 0.0, -1.0], 0.0);
        rows
    }

    #[test]
    fn the_nearest_point_of_the_box_and_the_disc_is_found() {
        // min |p - (3, 0)|^2 over the box [-1, 1]^2 and |p| <= 0.5: p = (0.5, 0)
        let prog = Program::new(&unit_box(), &Point::new(0.0, 0.0), 0.5, 1.0, [-6.0, 0.0, 0.0]);
        let Solve::Solved(p, _) = prog.solve().unwrap() else { panic!("not solved") };
        assert!((p.x - 0.5).abs() < 1e-6 && p.y.abs() < 1e-6, "{p:?}");
    }

    #[test]
    fn an_empty_feasible_set_is_an_outcome_not_an_error() {
        let mut rows = unit_box();
        rows.push([-1.0, 0.0, 0.0], -2.0); // x >= 2, outside the box
        let prog = Program::new(&rows, &Point::new(0.0, 0.0), 5.0, 1.0, [0.0, 0.0, 0.0]);
        assert_eq!(prog.solve().unwrap(), Solve::Infeasible);
    }

    #[test]
    fn a_malformed_cone_dimension_is_a_set_up_error() {
        // the second-order cone claims 4 rows where the program has 3
        let prog = Program::new(&unit_box(), &Point::new(0.0, 0.0), 0.5, 1.0, [0.0; 3])
            .with_cones(vec![SupportedConeT::NonnegativeConeT(6), SupportedConeT::SecondOrderConeT(4)]);
        let err = prog.solve().unwrap_err();
        assert!(matches!(err, RefineError::Setup(_)), "{err:?}");
        assert!(err.to_string().contains("clarabel set-up"), "{err}");
    }
}
