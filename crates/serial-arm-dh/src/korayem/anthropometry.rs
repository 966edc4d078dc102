//! Segment inertial parameters of the human arm from de Leva (1996), and the inertial model
//! of Korayem's 6-DOF arm built from them.
//!
//! **Source.** P. de Leva, "Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters",
//! *Journal of Biomechanics* 29(9), 1223-1230, 1996, Table 4 (the Zatsiorsky-Seluyanov
//! gamma-scan data of young adult Caucasians, re-referenced to joint centres). For each segment:
//! the mass as a fraction of body mass, the centre of mass as a fraction of the segment length
//! from the proximal end, the radii of gyration about the sagittal, transverse and longitudinal
//! axes as fractions of the segment length, and the mean segment length:
//!
//! | segment (ends) | sex | mass % | CM % | r_sag % | r_trans % | r_lon % | length mm |
//! |---|---|---|---|---|---|---|---|
//! | upper arm (SJC-EJC) | male | 2.71 | 57.72 | 28.5 | 26.9 | 15.8 | 281.7 |
//! | forearm (EJC-WJC) | male | 1.62 | 45.74 | 27.6 | 26.5 | 12.1 | 268.9 |
//! | hand (WJC-MET3) | male | 0.61 | 79.00 | 62.8 | 51.3 | 40.1 | 86.2 |
//! | upper arm (SJC-EJC) | female | 2.55 | 57.54 | 27.8 | 26.0 | 14.8 | 275.1 |
//! | forearm (EJC-WJC) | female | 1.38 | 45.59 | 26.1 | 25.7 | 9.4 | 264.3 |
//! | hand (WJC-MET3) | female | 0.56 | 74.74 | 63.1 | 45.4 | 33.5 | 78.0 |
//!
//! de Leva's reference subjects: male 73.0 kg and 1.741 m, female 61.9 kg and 1.735 m. SJC, EJC,
//! WJC: shoulder, elbow, wrist joint centres; MET3: the third metacarpale. Masses scale with the
//! body mass, lengths with the stature ([`SegmentParams::scaled`]); moments of inertia are
//! `m (r L)²`.
//!
//! **Korayem's arm** ([`korayem_inertia`]): the upper-arm segment is the link carrying the
//! shoulder-elbow line (rigid with joints 3-5, the outer shoulder), the forearm the link
//! carrying the elbow-wrist line (joint 6, the elbow). Their lengths are the chain's own (0.27 m
//! and 0.23 m in the paper, Sec. 4), so the kinematic and inertial models agree; the stature
//! only scales the hand, which is lumped into the forearm link in line with it (a neutral
//! wrist: the paper's model ends at the wrist and the hand grips the rim). The shoulder link
//! (clavicle and scapula) is massless: de Leva, like most tables, counts the shoulder girdle in
//! the trunk. The transverse axis of both arm segments is the elbow's flexion axis, the
//! sagittal axis completes the right-handed frame.

use super::model::KorayemGeometry;
use crate::dynamics::{DynamicChain, DynamicsError, LinkInertia, Result};
use kin_core::dh::DhLink;
use nalgebra::{Isometry3, Matrix3, Point3, SVector, Vector3};
use serde::{Deserialize, Serialize};

/// Biological sex of the anthropometric table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Sex {
    /// de Leva's male table.
    #[default]
    Male,
    /// de Leva's female table.
    Female,
}

/// The arm segments of de Leva's Table 4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Segment {
    /// Shoulder joint centre to elbow joint centre.
    UpperArm,
    /// Elbow joint centre to wrist joint centre.
    Forearm,
    /// Wrist joint centre to the third metacarpale.
    Hand,
}

/// The subject: body mass, stature and which table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BodyParams {
    /// Body mass (kg).
    pub mass_kg: f64,
    /// Stature (m).
    pub height_m: f64,
    /// Male or female table.
    pub sex: Sex,
    /// Lump the hand into the forearm link (true: the hand grips the hand rim).
    pub include_hand: bool,
}

impl Default for BodyParams {
    /// de Leva's reference male, 73.0 kg and 1.741 m, with the hand.
    fn default() -> Self {
        Self { mass_kg: 73.0, height_m: 1.741, sex: Sex::Male, include_hand: true }
    }
}

impl BodyParams {
    /// Checks the body mass lies in [1, 500] kg and the stature in [0.3, 3] m.
    pub fn validate(&self) -> Result<()> {
        kin_core::input::in_range("body mass (kg)", self.mass_kg, 1.0, 500.0)?;
        kin_core::input::in_range("stature (m)", self.height_m, 0.3, 3.0)?;
        Ok(())
    }
}

/// One row of de Leva (1996), Table 4, as fractions and metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SegmentRow {
    /// Mass over body mass.
    pub mass_fraction: f64,
    /// Centre of mass from the proximal end over the segment length.
    pub com_fraction: f64,
    /// Radius of gyration about the sagittal axis over the segment length.
    pub r_sagittal: f64,
    /// Radius of gyration about the transverse axis over the segment length.
    pub r_transverse: f64,
    /// Radius of gyration about the longitudinal axis over the segment length.
    pub r_longitudinal: f64,
    /// Mean segment length of the reference subjects (m).
    pub length_m: f64,
}

/// de Leva's reference body mass (kg) and stature (m).
pub fn reference_subject(sex: Sex) -> (f64, f64) {
    match sex {
        Sex::Male => (73.0, 1.741),
        Sex::Female => (61.9, 1.735),
    }
}

/// The row of de Leva (1996), Table 4 (numbers in the module doc).
pub fn de_leva_row(segment: Segment, sex: Sex) -> SegmentRow {
    let row = |m: f64, c: f64, s: f64, t: f64, l: f64, len_mm: f64| SegmentRow {
        mass_fraction: m / 100.0,
        com_fraction: c / 100.0,
        r_sagittal: s / 100.0,
        r_transverse: t / 100.0,
        r_longitudinal: l / 100.0,
        length_m: len_mm / 1000.0,
    };
    match (segment, sex) {
        (Segment::UpperArm, Sex::Male) => row(2.71, 57.72, 28.5, 26.9, 15.8, 281.7),
        (Segment::Forearm, Sex::Male) => row(1.62, 45.74, 27.6, 26.5, 12.1, 268.9),
        (Segment::Hand, Sex::Male) => row(0.61, 79.00, 62.8, 51.3, 40.1, 86.2),
        (Segment::UpperArm, Sex::Female) => row(2.55, 57.54, 27.8, 26.0, 14.8, 275.1),
        (Segment::Forearm, Sex::Female) => row(1.38, 45.59, 26.1, 25.7, 9.4, 264.3),
        (Segment::Hand, Sex::Female) => row(0.56, 74.74, 63.1, 45.4, 33.5, 78.0),
    }
}

/// A segment's parameters for one subject.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SegmentParams {
    /// Mass (kg).
    pub mass: f64,
    /// Length (m).
    pub length: f64,
    /// The table row (fractions).
    pub row: SegmentRow,
}

impl SegmentParams {
    /// de Leva's row for `segment`, the mass scaled by the body mass and the length by the
    /// stature relative to de Leva's reference subject.
    ///
    /// ```
    /// use serial_arm_dh::korayem::anthropometry::{BodyParams, Segment, SegmentParams};
    /// let s = SegmentParams::scaled(Segment::UpperArm, &BodyParams::default()).unwrap();
    /// assert!((s.mass - 0.0271 * 73.0).abs() < 1e-12 && (s.length - 0.2817).abs() < 1e-12);
    /// ```
    pub fn scaled(segment: Segment, body: &BodyParams) -> Result<Self> {
        body.validate()?;
        let row = de_leva_row(segment, body.sex);
        let (_, h_ref) = reference_subject(body.sex);
        Ok(Self { mass: row.mass_fraction * body.mass_kg, length: row.length_m * body.height_m / h_ref, row })
    }

    /// The segment as a rigid body between `proximal` and `distal` (link-frame points; their
    /// distance replaces the table length), its transverse axis the part of `transverse` normal
    /// to the segment: centre of mass at `com_fraction` of the way, inertia
    /// `m L² (r_sag² s sᵀ + r_trans² t tᵀ + r_lon² u uᵀ)` about it.
    pub fn body(
        &self,
        proximal: Vector3<f64>,
        distal: Vector3<f64>,
        transverse: Vector3<f64>,
    ) -> Result<LinkInertia> {
        let axis = distal - proximal;
        let len = axis.norm();
        let u = axis / len;
        let t_raw = transverse - u * u.dot(&transverse);
        if !(len > 1e-9 && len <= crate::error::MAX_LENGTH_M && t_raw.norm() > 1e-9) {
            return Err(DynamicsError::Segment {
                reason: "zero or non-finite length, or a transverse axis along the segment",
            });
        }
        let t = t_raw.normalize();
        let s = t.cross(&u);
        let r = self.row;
        let ml2 = self.mass * len * len;
        let outer = |v: &Vector3<f64>| v * v.transpose();
        let inertia: Matrix3<f64> = (outer(&s) * r.r_sagittal.powi(2)
            + outer(&t) * r.r_transverse.powi(2)
            + outer(&u) * r.r_longitudinal.powi(2))
            * ml2;
        Ok(LinkInertia { mass: self.mass, com: proximal + axis * r.com_fraction, inertia })
    }
}

/// Where a segment sits in a DH chain: from the origin of DH frame `from` to the origin of
/// frame `to` (0 = base), carried by link `to` (1-based, as in Korayem's Table 1), its
/// transverse axis the axis of joint `transverse_joint` (1-based).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentPlacement {
    /// Frame at the proximal joint centre.
    pub from: usize,
    /// Frame at the distal joint centre; the segment is rigid with link `to`.
    pub to: usize,
    /// The joint whose axis is the segment's transverse (flexion) axis.
    pub transverse_joint: usize,
}

/// Korayem's placements: the upper arm from the shoulder centre (frame 2, after the inner
/// shoulder) to the elbow (frame 5), the forearm from the elbow (frame 5) to the wrist (frame
/// 6); both flex about the elbow axis, joint 6.
pub const KORAYEM_UPPER_ARM: SegmentPlacement = SegmentPlacement { from: 2, to: 5, transverse_joint: 6 };
/// See [`KORAYEM_UPPER_ARM`].
pub const KORAYEM_FOREARM: SegmentPlacement = SegmentPlacement { from: 5, to: 6, transverse_joint: 6 };

/// Base-frame poses of DH frames `0..=N` at `q`.
fn all_frames<const N: usize>(links: &[DhLink; N], q: &SVector<f64, N>) -> Vec<Isometry3<f64>> {
    let mut out = Vec::with_capacity(N + 1);
    let mut t = Isometry3::identity();
    out.push(t);
    for (l, &qi) in links.iter().zip(q.iter()) {
        t *= l.transform(qi);
        out.push(t);
    }
    out
}

/// The base-frame axis (direction) of joint `j` (1-based) given the frames `0..=N`: `z` of
/// frame `j - 1` in standard DH, of frame `j` in modified DH.
fn joint_axis(links: &[DhLink], frames: &[Isometry3<f64>], j: usize) -> Vector3<f64> {
    let f = match links[j - 1].convention {
        kin_core::dh::DhConvention::Standard => frames[j - 1],
        kin_core::dh::DhConvention::Modified => frames[j],
    };
    f.rotation * Vector3::z()
}

/// The segment's two end points and transverse axis in link `to`'s frame, checked to be
/// fixed in that link (the same at two configurations to 1e-12).
fn placement_in_link<const N: usize>(
    links: &[DhLink; N],
    p: &SegmentPlacement,
) -> Result<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
    if p.from >= p.to || p.to > N || p.transverse_joint == 0 || p.transverse_joint > N {
        return Err(DynamicsError::Segment {
            reason: "the placement needs from < to <= joints and 1 <= transverse_joint <= joints",
        });
    }
    let local = |q: &SVector<f64, N>| {
        let f = all_frames(links, q);
        let inv = f[p.to].inverse();
        let prox = (inv * Point3::from(f[p.from].translation.vector)).coords;
        let dist = (inv * Point3::from(f[p.to].translation.vector)).coords;
        let axis = inv.rotation * joint_axis(links, &f, p.transverse_joint);
        (prox, dist, axis)
    };
    let a = local(&SVector::zeros());
    let b = local(&SVector::from_fn(|i, _| 0.3 + 0.17 * i as f64));
    if (a.0 - b.0).norm() > 1e-12 || (a.2 - b.2).norm() > 1e-12 {
        return Err(DynamicsError::Segment {
            reason: "the proximal joint centre or the flexion axis is not fixed in the carrying link's frame",
        });
    }
    Ok(a)
}

/// Inertial parameters of every link of a 6-DOF arm with Korayem's structure
/// ([`KORAYEM_UPPER_ARM`], [`KORAYEM_FOREARM`]; see the module doc), each in its link's DH
/// frame: links 1-4 massless, link 5 the upper arm, link 6 the forearm (and the hand, if
/// `body.include_hand`).
pub fn korayem_inertia(links: &[DhLink; 6], body: &BodyParams) -> Result<[LinkInertia; 6]> {
    body.validate()?;
    let mut out = [LinkInertia::ZERO; 6];
    for (segment, place) in [(Segment::UpperArm, KORAYEM_UPPER_ARM), (Segment::Forearm, KORAYEM_FOREARM)] {
        let (prox, dist, axis) = placement_in_link(links, &place)?;
        out[place.to - 1] = SegmentParams::scaled(segment, body)?.body(prox, dist, axis)?;
    }
    if body.include_hand {
        let (prox, dist, axis) = placement_in_link(links, &KORAYEM_FOREARM)?;
        let hand = SegmentParams::scaled(Segment::Hand, body)?;
        let u = (dist - prox).normalize();
        let hand_body = hand.body(dist, dist + u * hand.length, axis)?;
        out[5] = out[5].combined(&hand_body);
    }
    Ok(out)
}

/// Korayem's arm ([`KorayemGeometry`], the matrices (3-1)) with de Leva's
/// inertias and gravity [`KORAYEM_GRAVITY`], ready for the dynamics.
pub fn korayem_dynamic_chain_with(geometry: &KorayemGeometry, body: &BodyParams) -> Result<DynamicChain<6>> {
    geometry.validate()?;
    let links = geometry.links();
    DynamicChain::new(links, korayem_inertia(&links, body)?)?.with_gravity(KORAYEM_GRAVITY)
}

/// Gravity in Korayem's base frame (m/s²): along **+z**. The text calls z cranial, but the
/// kinematic reading this crate takes ([`super::model`], [`super::path`]) hangs the arm along +z in
/// the base position of Table 2 and puts the hand rim (centre z = +0.45 m) below the shoulder,
/// where alone it is reachable; so +z points down. Recorded in docs/errata.md.
pub const KORAYEM_GRAVITY: Vector3<f64> = Vector3::new(0.0, 0.0, crate::dynamics::STANDARD_GRAVITY);

/// Korayem's arm with the paper's lengths and de Leva's inertias for `body`.
///
/// ```
/// use serial_arm_dh::korayem::anthropometry::{korayem_dynamic_chain, BodyParams};
/// let arm = korayem_dynamic_chain(&BodyParams::default()).unwrap();
/// // Upper arm, forearm and hand of de Leva's 73 kg man: 4.94 % of his mass.
/// assert!((arm.total_mass() - 0.0494 * 73.0).abs() < 1e-12);
/// ```
pub fn korayem_dynamic_chain(body: &BodyParams) -> Result<DynamicChain<6>> {
    korayem_dynamic_chain_with(&KorayemGeometry::default(), body)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn de_leva_numbers_and_scaling() {
        let body = BodyParams { mass_kg: 80.0, height_m: 1.90, ..BodyParams::default() };
        let f = SegmentParams::scaled(Segment::Forearm, &body).unwrap();
        assert!((f.mass - 0.0162 * 80.0).abs() < 1e-12);
        assert!((f.length - 0.2689 * 1.90 / 1.741).abs() < 1e-12);
        // Total arm (upper arm + forearm + hand): 4.94 % of body mass for men, 4.49 % for women.
        let total = |sex| {
            [Segment::UpperArm, Segment::Forearm, Segment::Hand]
                .iter()
                .map(|&s| de_leva_row(s, sex).mass_fraction)
                .sum::<f64>()
        };
        assert!((total(Sex::Male) - 0.0494).abs() < 1e-12);
        assert!((total(Sex::Female) - 0.0449).abs() < 1e-12);
        let bad = BodyParams { mass_kg: f64::NAN, ..BodyParams::default() };
        assert!(SegmentParams::scaled(Segment::Hand, &bad).unwrap_err().to_string().contains("body mass"));
        let bad = BodyParams { height_m: 12.0, ..BodyParams::default() };
        assert!(bad.validate().unwrap_err().to_string().contains("[0.3, 3]"));
    }

    #[test]
    fn segment_body_has_the_table_moments() {
        let s = SegmentParams::scaled(Segment::UpperArm, &BodyParams::default()).unwrap();
        let l = 0.3;
        let b = s.body(Vector3::zeros(), Vector3::new(0.0, 0.0, -l), Vector3::x()).unwrap();
        let ml2 = s.mass * l * l;
        assert!((b.com.z + 0.5772 * l).abs() < 1e-15);
        assert!((b.inertia[(0, 0)] - ml2 * 0.269f64.powi(2)).abs() < 1e-15); // transverse = x
        assert!((b.inertia[(1, 1)] - ml2 * 0.285f64.powi(2)).abs() < 1e-15); // sagittal = y
        assert!((b.inertia[(2, 2)] - ml2 * 0.158f64.powi(2)).abs() < 1e-15); // longitudinal
        assert!(b.validate(0).is_ok());
        assert!(s.body(Vector3::zeros(), Vector3::zeros(), Vector3::x()).is_err());
        assert!(s.body(Vector3::zeros(), Vector3::x(), Vector3::x()).is_err());
    }

    #[test]
    fn korayem_inertia_places_the_segments_on_the_links() {
        let links = KorayemGeometry::default().links();
        let body = BodyParams::default();
        let inertia = korayem_inertia(&links, &body).unwrap();
        assert!(inertia[..4].iter().all(|b| b.mass == 0.0));
        assert!((inertia[4].mass - 0.0271 * 73.0).abs() < 1e-12);
        assert!((inertia[5].mass - (0.0162 + 0.0061) * 73.0).abs() < 1e-12);
        // The upper arm's centre of mass lies 57.72 % of the way from the shoulder centre to
        // the elbow, whatever the configuration.
        let q = SVector::<f64, 6>::from_column_slice(&[0.1, -0.2, -0.4, -1.2, 1.5, 0.8]);
        let f = all_frames(&links, &q);
        let com = (f[5] * Point3::from(inertia[4].com)).coords;
        let (sh, el) = (f[2].translation.vector, f[5].translation.vector);
        assert!((com - (sh + (el - sh) * 0.5772)).norm() < 1e-12);
        assert!(((el - sh).norm() - 0.27).abs() < 1e-12);
        let no_hand = korayem_inertia(&links, &BodyParams { include_hand: false, ..body }).unwrap();
        assert!((no_hand[5].mass - 0.0162 * 73.0).abs() < 1e-12);
        // A placement whose proximal point is not fixed in the link is refused.
        let bad = SegmentPlacement { from: 0, to: 5, transverse_joint: 6 };
        assert!(placement_in_link(&links, &bad).is_err());
    }
}
