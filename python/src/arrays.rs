//! numpy in and out: every array argument is read through `np.asarray(x, dtype=float64)`
//! semantics (lists, integer arrays, non-contiguous and Fortran-ordered views are accepted and
//! copied), its shape checked, and its size capped before anything is allocated.

use numpy::ndarray::{ArrayView1, ArrayView2, ArrayViewD};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayDyn, PyArrayLike1, PyArrayLike2, PyArrayLikeDyn,
};
use pyo3::prelude::*;

use crate::errors::input;

/// The largest batch one call takes (rows): 2^26, about 67 million (a (2^26, 16) result is 8 GiB).
pub const MAX_BATCH: usize = 1 << 26;

/// A 1-D float array argument.
pub type Vector<'py> = PyArrayLike1<'py, f64, AllowTypeChange>;
/// A 2-D float array argument.
pub type Matrix<'py> = PyArrayLike2<'py, f64, AllowTypeChange>;
/// Two results (a batch's values and its errors).
pub type ArrayPair<'py> = (Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArrayDyn<f64>>);
/// A float array argument of any dimension.
pub type Tensor<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// `a` as a fixed-size array of `name`, exactly `K` entries.
pub fn fixed<const K: usize>(name: &str, a: &ArrayView1<'_, f64>) -> PyResult<[f64; K]> {
    if a.len() != K {
        return Err(input(format!("{name}: expected {K} values, got an array of shape ({},)", a.len())));
    }
    Ok(core::array::from_fn(|i| a[i]))
}

/// `a` as a vector of `name` with exactly `n` entries.
pub fn exact(name: &str, a: &ArrayView1<'_, f64>, n: usize) -> PyResult<Vec<f64>> {
    if a.len() != n {
        return Err(input(format!("{name}: expected {n} values, got an array of shape ({},)", a.len())));
    }
    Ok(a.iter().copied().collect())
}

/// The rows of an (M, `cols`) array of `name`, row-major, M capped at [`MAX_BATCH`].
pub fn rows(name: &str, a: &ArrayView2<'_, f64>, cols: usize) -> PyResult<(usize, Vec<f64>)> {
    let (m, c) = a.dim();
    if c != cols {
        return Err(input(format!("{name}: expected shape (M, {cols}), got ({m}, {c})")));
    }
    if m > MAX_BATCH {
        return Err(input(format!("{name}: {m} rows is above the limit {MAX_BATCH}")));
    }
    Ok((m, a.iter().copied().collect()))
}

/// A 4x4 homogeneous transform (or a 3x4 [R | p]) as rotation rows and translation, checked
/// for shape only (the library checks the numbers).
pub fn transform(name: &str, a: &ArrayView2<'_, f64>) -> PyResult<([[f64; 3]; 3], [f64; 3])> {
    let (r, c) = a.dim();
    if !((r == 4 || r == 3) && c == 4) {
        return Err(input(format!("{name}: expected a 4x4 homogeneous transform, got shape ({r}, {c})")));
    }
    if r == 4 {
        let last = [a[(3, 0)], a[(3, 1)], a[(3, 2)], a[(3, 3)]];
        if last != [0.0, 0.0, 0.0, 1.0] {
            return Err(input(format!(
                "{name}: the last row of a homogeneous transform must be [0, 0, 0, 1], got {last:?}"
            )));
        }
    }
    Ok((core::array::from_fn(|i| core::array::from_fn(|j| a[(i, j)])), core::array::from_fn(|i| a[(i, 3)])))
}

/// A stack of transforms (M, 4, 4) or one (4, 4), as row-major 16-value blocks.
pub fn transforms(name: &str, a: &ArrayViewD<'_, f64>) -> PyResult<(usize, Vec<f64>)> {
    let shape = a.shape();
    let m = match shape {
        [m, 4, 4] => *m,
        _ => return Err(input(format!("{name}: expected shape (M, 4, 4), got {shape:?}"))),
    };
    if m > MAX_BATCH {
        return Err(input(format!("{name}: {m} transforms is above the limit {MAX_BATCH}")));
    }
    Ok((m, a.iter().copied().collect()))
}

/// A 1-D result.
pub fn vec1(py: Python<'_>, v: Vec<f64>) -> Bound<'_, PyArray1<f64>> {
    v.into_pyarray(py)
}

/// A result of shape `shape` from its row-major values.
pub fn shaped<'py>(py: Python<'py>, v: Vec<f64>, shape: &[usize]) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let a = numpy::ndarray::ArrayD::from_shape_vec(shape.to_vec(), v)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("result shape {shape:?}: {e}")))?;
    Ok(a.into_pyarray(py))
}

/// A 2-D result of `r` x `c` from row-major values.
pub fn mat<'py>(py: Python<'py>, v: Vec<f64>, r: usize, c: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let a = numpy::ndarray::Array2::from_shape_vec((r, c), v)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("result shape ({r}, {c}): {e}")))?;
    Ok(a.into_pyarray(py))
}

/// A 4x4 homogeneous matrix, row-major, from a rotation (row-major) and a translation.
pub fn homogeneous(r: &nalgebra::Matrix3<f64>, p: &nalgebra::Vector3<f64>) -> [f64; 16] {
    [
        r[(0, 0)],
        r[(0, 1)],
        r[(0, 2)],
        p[0],
        r[(1, 0)],
        r[(1, 1)],
        r[(1, 2)],
        p[1],
        r[(2, 0)],
        r[(2, 1)],
        r[(2, 2)],
        p[2],
        0.0,
        0.0,
        0.0,
        1.0,
    ]
}

/// A 4x4 homogeneous matrix of an isometry, row-major.
pub fn iso16(g: &nalgebra::Isometry3<f64>) -> [f64; 16] {
    homogeneous(g.rotation.to_rotation_matrix().matrix(), &g.translation.vector)
}

/// A 3x3 matrix, row-major.
pub fn m3(m: &nalgebra::Matrix3<f64>) -> Vec<f64> {
    (0..3).flat_map(|i| (0..3).map(move |j| m[(i, j)])).collect()
}

/// A rotation matrix from a 3x3 argument, checked for shape only.
pub fn rotation(name: &str, a: &ArrayView2<'_, f64>) -> PyResult<nalgebra::Matrix3<f64>> {
    if a.dim() != (3, 3) {
        return Err(input(format!("{name}: expected a 3x3 rotation matrix, got shape {:?}", a.dim())));
    }
    Ok(nalgebra::Matrix3::from_fn(|i, j| a[(i, j)]))
}
