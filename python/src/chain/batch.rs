//! Batch calls of `Chain`: forward kinematics, Jacobians and inverse kinematics over an
//! (M, dof) array in one call, without the GIL, on rayon. Results are in row order whatever
//! the thread count; the first failing row (lowest index) is the error, named by its index.

use nalgebra::{SVector, Vector3};
use pyo3::prelude::*;
use rayon::prelude::*;
use serial_arm_dh::SerialChain;
use serial_arm_dh::inverse::{IkParams, solve_pose, solve_position};

use super::{AnyChain, Chain, dispatch, ik_params, jac_rows, pose_of, pose16, seed_of};
use crate::arrays::{self, Matrix, Tensor};
use crate::errors::{Fault, detached, input};

/// Rows per rayon task: large enough that scheduling costs nothing against the kernels.
const CHUNK: usize = 1024;

/// `f(row, out)` over the rows of `q` (M x N, row-major), each writing `width` values; the
/// first failing row is the error.
fn rows_par<const N: usize>(
    q: &[f64],
    width: usize,
    f: impl Fn(&SVector<f64, N>, &mut [f64]) -> Result<(), Fault> + Sync,
) -> Result<Vec<f64>, Fault> {
    let m = q.len() / N;
    let mut out = vec![0.0; m * width];
    let errors: Vec<Option<Fault>> = out
        .par_chunks_mut(CHUNK * width)
        .zip(q.par_chunks(CHUNK * N))
        .enumerate()
        .map(|(k, (o, qs))| {
            for (i, (row, qi)) in o.chunks_mut(width).zip(qs.chunks(N)).enumerate() {
                let v = SVector::<f64, N>::from_column_slice(qi);
                if let Err(e) = f(&v, row) {
                    return Some(e.at(format!("row {}", k * CHUNK + i)));
                }
            }
            None
        })
        .collect();
    match errors.into_iter().flatten().next() {
        Some(e) => Err(e),
        None => Ok(out),
    }
}

fn fk_batch<const N: usize>(c: &SerialChain<N>, q: &[f64]) -> Result<Vec<f64>, Fault> {
    rows_par::<N>(q, 16, |v, out| {
        out.copy_from_slice(&pose16(&c.end_pose(v)?));
        Ok(())
    })
}

fn position_batch<const N: usize>(c: &SerialChain<N>, q: &[f64]) -> Result<Vec<f64>, Fault> {
    rows_par::<N>(q, 3, |v, out| {
        out.copy_from_slice(c.end_pose(v)?.translation.as_slice());
        Ok(())
    })
}

fn jacobian_batch<const N: usize>(c: &SerialChain<N>, q: &[f64]) -> Result<Vec<f64>, Fault> {
    rows_par::<N>(q, 6 * N, |v, out| {
        let mut rows = Vec::with_capacity(6 * N);
        jac_rows(&c.jacobian(v)?, &mut rows);
        out.copy_from_slice(&rows);
        Ok(())
    })
}

/// The seeds of a batch: one row per target, or one seed for all, or the default.
fn seed_rows<const N: usize>(
    c: &SerialChain<N>,
    seeds: &Option<(usize, Vec<f64>)>,
    m: usize,
) -> Result<Vec<f64>, Fault> {
    match seeds {
        Some((rows, s)) if *rows == m => Ok(s.clone()),
        Some((1, s)) => Ok(s.iter().copied().cycle().take(m * N).collect()),
        Some((rows, _)) => Err(Fault::input(format!("seeds: {rows} rows for {m} targets (give 1 or {m})"))),
        None => Ok(seed_of(c, None)?.iter().copied().cycle().take(m * N).collect()),
    }
}

fn ik_position_batch<const N: usize>(
    c: &SerialChain<N>,
    targets: &[f64],
    seeds: &Option<(usize, Vec<f64>)>,
    p: &IkParams,
) -> Result<Vec<f64>, Fault> {
    let m = targets.len() / 3;
    let s = seed_rows(c, seeds, m)?;
    let mut packed: Vec<f64> = Vec::with_capacity(m * (N + 3));
    for i in 0..m {
        packed.extend_from_slice(&s[i * N..(i + 1) * N]);
        packed.extend_from_slice(&targets[3 * i..3 * i + 3]);
    }
    rows_packed::<N, 3>(&packed, N + 1, |seed, t, out| {
        let sol = solve_position(c, &Vector3::from_column_slice(t), seed, p)?;
        out[..N].copy_from_slice(sol.joints.as_slice());
        out[N] = sol.residual_m;
        Ok(())
    })
}

fn ik_pose_batch<const N: usize>(
    c: &SerialChain<N>,
    targets: &[f64],
    seeds: &Option<(usize, Vec<f64>)>,
    p: &IkParams,
) -> Result<Vec<f64>, Fault> {
    let m = targets.len() / 16;
    let s = seed_rows(c, seeds, m)?;
    let mut packed: Vec<f64> = Vec::with_capacity(m * (N + 16));
    for i in 0..m {
        packed.extend_from_slice(&s[i * N..(i + 1) * N]);
        packed.extend_from_slice(&targets[16 * i..16 * i + 16]);
    }
    rows_packed::<N, 16>(&packed, N + 2, |seed, t, out| {
        if t[12..16] != [0.0, 0.0, 0.0, 1.0] {
            return Err(Fault::input("the last row of a homogeneous transform must be [0, 0, 0, 1]"));
        }
        let pose =
            pose_of(core::array::from_fn(|i| core::array::from_fn(|j| t[4 * i + j])), [t[3], t[7], t[11]]);
        let sol = solve_pose(c, &pose, seed, p)?;
        out[..N].copy_from_slice(sol.joints.as_slice());
        out[N] = sol.pos_err_m;
        out[N + 1] = sol.ang_err_rad;
        Ok(())
    })
}

/// Rows of N seed values followed by K target values: `f(seed, target, out)`, one task per row
/// (each solve is long enough to be a task of its own).
fn rows_packed<const N: usize, const K: usize>(
    packed: &[f64],
    width: usize,
    f: impl Fn(&SVector<f64, N>, &[f64], &mut [f64]) -> Result<(), Fault> + Sync,
) -> Result<Vec<f64>, Fault> {
    let m = packed.len() / (N + K);
    let mut out = vec![0.0; m * width];
    let errors: Vec<Option<Fault>> = out
        .par_chunks_mut(width)
        .zip(packed.par_chunks(N + K))
        .enumerate()
        .map(|(i, (o, row))| {
            let seed = SVector::<f64, N>::from_column_slice(&row[..N]);
            f(&seed, &row[N..], o).err().map(|e| e.at(format!("row {i}")))
        })
        .collect();
    match errors.into_iter().flatten().next() {
        Some(e) => Err(e),
        None => Ok(out),
    }
}

fn rust_fk_throughput<const N: usize>(c: &SerialChain<N>, q: &[f64]) -> Result<Vec<f64>, Fault> {
    fk_batch(c, q)
}

fn dof(inner: &AnyChain) -> usize {
    fn n<const N: usize>(_: &SerialChain<N>) -> usize {
        N
    }
    dispatch!(inner, n())
}

/// The batch methods; `Chain`'s `#[pymethods]` (in `mod.rs`) call them.
impl Chain {
    /// End poses of every row of `q` (M, dof): (M, 4, 4).
    pub(super) fn batch_fk_batch<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'_>,
    ) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        let (m, q) = arrays::rows("q", &q.as_array(), dof(&self.inner))?;
        let inner = &self.inner;
        let v = detached(py, || dispatch!(inner, fk_batch(&q)))?;
        arrays::shaped(py, v, &[m, 4, 4])
    }

    /// End points of every row of `q` (M, dof): (M, 3).
    pub(super) fn batch_position_batch<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'_>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let (m, q) = arrays::rows("q", &q.as_array(), dof(&self.inner))?;
        let inner = &self.inner;
        let v = detached(py, || dispatch!(inner, position_batch(&q)))?;
        arrays::mat(py, v, m, 3)
    }

    /// Jacobians of every row of `q` (M, dof): (M, 6, dof).
    pub(super) fn batch_jacobian_batch<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'_>,
    ) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        let n = dof(&self.inner);
        let (m, q) = arrays::rows("q", &q.as_array(), n)?;
        let inner = &self.inner;
        let v = detached(py, || dispatch!(inner, jacobian_batch(&q)))?;
        arrays::shaped(py, v, &[m, 6, n])
    }

    /// Position IK of every target row (M, 3), or full-pose IK of every (M, 4, 4) target, from
    /// `seeds` (M, dof) or one (dof,) seed (default: mid-range). Returns (q (M, dof), errors):
    /// errors (M,) position residuals (m), or (M, 2) position and orientation errors.
    pub(super) fn batch_ik_batch<'py>(
        &self,
        py: Python<'py>,
        targets: Tensor<'_>,
        seeds: Option<Tensor<'_>>,
        tol: Option<f64>,
        max_iters: Option<usize>,
        restarts: Option<usize>,
    ) -> PyResult<arrays::ArrayPair<'py>> {
        let n = dof(&self.inner);
        let t = targets.as_array();
        let seeds = match seeds {
            None => None,
            Some(s) => {
                let s = s.as_array();
                match s.shape() {
                    [k] if *k == n => Some((1, s.iter().copied().collect())),
                    [m, k] if *k == n && *m <= arrays::MAX_BATCH => Some((*m, s.iter().copied().collect())),
                    shape => {
                        return Err(input(format!(
                            "seeds: expected shape ({n},) or (M, {n}), got {shape:?}"
                        )));
                    }
                }
            }
        };
        let p = ik_params(tol, max_iters, restarts);
        let inner = &self.inner;
        let (m, width, v) = match t.shape() {
            [m, 3] if *m <= arrays::MAX_BATCH => {
                let flat: Vec<f64> = t.iter().copied().collect();
                (*m, n + 1, detached(py, || dispatch!(inner, ik_position_batch(&flat, &seeds, &p)))?)
            }
            [_, 4, 4] => {
                let (m, flat) = arrays::transforms("targets", &t)?;
                (m, n + 2, detached(py, || dispatch!(inner, ik_pose_batch(&flat, &seeds, &p)))?)
            }
            shape => {
                return Err(input(format!("targets: expected shape (M, 3) or (M, 4, 4), got {shape:?}")));
            }
        };
        let mut q = Vec::with_capacity(m * n);
        let mut err = Vec::with_capacity(m * (width - n));
        for row in v.chunks(width) {
            q.extend_from_slice(&row[..n]);
            err.extend_from_slice(&row[n..]);
        }
        let err_shape: Vec<usize> = if width - n == 1 { vec![m] } else { vec![m, width - n] };
        Ok((arrays::shaped(py, q, &[m, n])?, arrays::shaped(py, err, &err_shape)?))
    }

    /// For the benchmark: seconds the Rust batch kernel takes on `q` (M, dof) alone, copied
    /// in and out in Rust (no numpy): the reference `fk_batch` is measured against.
    pub(super) fn batch_rust_fk_batch_seconds(&self, py: Python<'_>, q: Matrix<'_>) -> PyResult<f64> {
        let (_, q) = arrays::rows("q", &q.as_array(), dof(&self.inner))?;
        let inner = &self.inner;
        detached(py, || {
            let start = std::time::Instant::now();
            let v = dispatch!(inner, rust_fk_throughput(&q))?;
            let dt = start.elapsed().as_secs_f64();
            std::hint::black_box(v);
            Ok(dt)
        })
    }
}
