//! Local refinement of the best designs under the constraints: argmin's Nelder-Mead simplex in
//! the unit cube of the parameters, from the best feasible design of each objective in turn.
//!
//! The cost is the objective (as a cost to minimise); a design outside the parameter box, one
//! the validation rejects and one that breaks a constraint get penalties above every feasible
//! cost (a barrier the simplex retreats from), so the refined design is feasible whenever it
//! differs from its start. The gain is reported in the objective's own unit.

use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;
use serde::Serialize;

use super::evaluate::{Origin, Record, Status, evaluate};
use super::sample::{scale, unscale};
use super::space::Space;

/// Cost of a design the validation or a metric rejects.
const INVALID_COST: f64 = 1e12;
/// Base cost of a design that breaks a constraint (plus its relative violation).
const INFEASIBLE_COST: f64 = 1e9;
/// Edge of the starting simplex in the unit cube.
const SIMPLEX_EDGE: f64 = 0.05;

/// One refinement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Refinement {
    /// The starting design.
    pub start: Origin,
    /// The objective refined (index into [`Space::objectives`]).
    pub objective: usize,
    /// Its metric's value at the start.
    pub before: f64,
    /// Its value after refinement.
    pub after: f64,
    /// The improvement in the objective's direction (>= 0).
    pub gain: f64,
    /// The refined design (the start again when nothing better was found).
    pub record: Record,
}

struct Problem<'a> {
    space: &'a Space,
    objective: usize,
}

impl Problem<'_> {
    fn cost_of(&self, rec: &Record) -> f64 {
        let (col, dir) = self.space.objectives[self.objective];
        match (&rec.status, rec.metrics[col]) {
            (Status::Feasible, Some(v)) => dir.to_cost(v),
            (Status::Infeasible(_), _) => INFEASIBLE_COST * (1.0 + self.violation(rec)),
            _ => INVALID_COST,
        }
    }

    /// Sum of relative constraint violations.
    fn violation(&self, rec: &Record) -> f64 {
        self.space
            .constraints
            .iter()
            .map(|c| {
                let v = rec.metrics[c.column].unwrap_or(f64::NAN);
                let scale = |b: f64| b.abs().max(1e-9);
                let under = if v < c.at_least { (c.at_least - v) / scale(c.at_least) } else { 0.0 };
                let over = if v > c.at_most { (v - c.at_most) / scale(c.at_most) } else { 0.0 };
                if v.is_nan() { 1.0 } else { (under + over).min(1e3) }
            })
            .sum()
    }
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Self::Param) -> Result<f64, ArgminError> {
        let outside: f64 = u.iter().map(|&x| (-x).max(x - 1.0).max(0.0)).sum();
        if !(outside == 0.0) {
            return Ok(INVALID_COST * (1.0 + outside.min(1e3)));
        }
        let rec = evaluate(self.space, Origin::Refined(0), scale(self.space, u));
        Ok(self.cost_of(&rec))
    }
}

/// The starting designs: the best feasible sample of objective 0, then of objective 1, ...,
/// cycling, each not yet chosen, up to `refine.designs`. Returns (record index, objective).
pub fn starts(space: &Space, records: &[Record]) -> Vec<(usize, usize)> {
    let n_obj = space.objectives.len();
    let mut chosen: Vec<(usize, usize)> = Vec::new();
    let mut round = 0;
    while chosen.len() < space.file.refine.designs && round < space.file.refine.designs * n_obj {
        let k = round % n_obj;
        round += 1;
        let (col, dir) = space.objectives[k];
        let best = records
            .iter()
            .enumerate()
            .filter(|(i, r)| {
                r.is_feasible() && matches!(r.origin, Origin::Sample(_)) && !chosen.iter().any(|c| c.0 == *i)
            })
            .filter_map(|(i, r)| Some((dir.to_cost(r.metrics[col]?), i)))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        if let Some((_, i)) = best {
            chosen.push((i, k));
        }
    }
    chosen
}

/// Refines each starting design (in parallel; each refinement is deterministic).
pub fn refine(space: &Space, records: &[Record]) -> Vec<Refinement> {
    let starts = starts(space, records);
    starts
        .par_iter()
        .enumerate()
        .with_max_len(1)
        .map(|(k, &(i, objective))| refine_one(space, &records[i], objective, k))
        .collect()
}

fn refine_one(space: &Space, start: &Record, objective: usize, k: usize) -> Refinement {
    let (col, dir) = space.objectives[objective];
    let before = start.metrics[col].unwrap_or(f64::NAN);
    let u0 = unscale(space, &start.parameters);
    let mut simplex = vec![u0.clone()];
    for d in 0..u0.len() {
        let mut v = u0.clone();
        v[d] = if v[d] + SIMPLEX_EDGE <= 1.0 { v[d] + SIMPLEX_EDGE } else { v[d] - SIMPLEX_EDGE };
        simplex.push(v);
    }
    let problem = Problem { space, objective };
    let best = NelderMead::new(simplex)
        .with_sd_tolerance(1e-10)
        .ok()
        .and_then(|solver| {
            Executor::new(problem, solver)
                .configure(|s| s.max_iters(space.file.refine.iterations as u64))
                .timer(false)
                .run()
                .ok()
        })
        .and_then(|res| res.state().get_best_param().cloned());
    let fallback = Record { origin: Origin::Refined(k), ..start.clone() };
    let record = best
        .map(|u| evaluate(space, Origin::Refined(k), scale(space, &u)))
        .filter(|r| r.is_feasible() && r.metrics[col].is_some_and(|v| dir.to_cost(v) < dir.to_cost(before)))
        .unwrap_or(fallback);
    let after = record.metrics[col].unwrap_or(before);
    Refinement {
        start: start.origin,
        objective,
        before,
        after,
        gain: dir.to_cost(before) - dir.to_cost(after),
        record,
    }
}
