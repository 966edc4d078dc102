//! A scene's workspace clouds: points with named metric values.

use serde::Serialize;

use super::{MAX_CLOUD_POINTS, MAX_METRICS, Result, SceneError, count, finite, name, point};

/// One metric of a cloud: a value per point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metric {
    pub(super) name: String,
    pub(super) unit: String,
    pub(super) values: Vec<f64>,
    pub(super) min: f64,
    pub(super) max: f64,
}

impl Metric {
    /// The name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The unit.
    pub fn unit(&self) -> &str {
        &self.unit
    }
    /// A value per point of the cloud.
    pub fn values(&self) -> &[f64] {
        &self.values
    }
    /// The smallest and largest value.
    pub fn range(&self) -> (f64, f64) {
        (self.min, self.max)
    }
}

/// A workspace as points, each with the values of one or more metrics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cloud {
    pub(super) name: String,
    pub(super) points: Vec<[f64; 3]>,
    pub(super) metrics: Vec<Metric>,
}

impl Cloud {
    /// A cloud of 1 to [`MAX_CLOUD_POINTS`] points with 1 to [`MAX_METRICS`] metrics `(name, unit,
    /// values)`, each with one finite value per point.
    pub fn new(name_: &str, points: Vec<[f64; 3]>, metrics: Vec<(&str, &str, Vec<f64>)>) -> Result<Self> {
        let name_ = name("cloud name", name_, false)?;
        count("cloud points", points.len(), 1, MAX_CLOUD_POINTS)?;
        count("cloud metrics", metrics.len(), 1, MAX_METRICS)?;
        for p in &points {
            point("cloud point", *p)?;
        }
        let metrics = metrics
            .into_iter()
            .map(|(m, unit, values)| {
                let m = name("metric name", m, false)?;
                if values.len() != points.len() {
                    return Err(SceneError::MetricLength {
                        cloud: name_.clone(),
                        metric: m,
                        values: values.len(),
                        points: points.len(),
                    });
                }
                let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
                for v in &values {
                    finite(|| format!("cloud {name_:?} metric {m:?} value"), *v)?;
                    (min, max) = (min.min(*v), max.max(*v));
                }
                Ok(Metric { name: m, unit: name("unit", unit, true)?, values, min, max })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self { name: name_, points, metrics })
    }

    /// The name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The points.
    pub fn points(&self) -> &[[f64; 3]] {
        &self.points
    }
    /// The metrics.
    pub fn metrics(&self) -> &[Metric] {
        &self.metrics
    }

    /// Every `stride`-th point (`stride >= 1`): a lighter cloud of the same metrics.
    pub fn decimated(&self, stride: usize) -> Result<Self> {
        count("decimation stride", stride, 1, usize::MAX)?;
        let keep = |v: &[f64]| v.iter().step_by(stride).copied().collect::<Vec<_>>();
        let points = self.points.iter().step_by(stride).copied().collect();
        let metrics =
            self.metrics.iter().map(|m| (m.name.as_str(), m.unit.as_str(), keep(&m.values))).collect();
        Cloud::new(&self.name, points, metrics)
    }
}
