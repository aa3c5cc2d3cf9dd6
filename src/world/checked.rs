//! Deserializers that refuse a bad number where it is written, so RON reports its line and
//! column: finite vectors, positive, non-negative and unit-interval scalars. Section types
//! use them as `#[serde(deserialize_with = "…")]`.

use glam::DVec3;
use serde::{Deserialize, Deserializer};

/// A vector with finite components (NaN and ±inf are refused where they are written).
pub fn finite<'de, D: Deserializer<'de>>(d: D) -> Result<DVec3, D::Error> {
    let v = DVec3::deserialize(d)?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!("expected a vector of finite numbers, found ({}, {}, {})", v.x, v.y, v.z)))
    }
}

/// An optional vector with finite components.
pub fn finite_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<DVec3>, D::Error> {
    finite(d).map(Some)
}

/// A list of vectors with finite components (the error names the entry).
pub fn finite_list<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<DVec3>, D::Error> {
    let list = Vec::<DVec3>::deserialize(d)?;
    match list.iter().position(|v| !v.is_finite()) {
        None => Ok(list),
        Some(k) => {
            let v = list[k];
            Err(serde::de::Error::custom(format!("entry {} of the list is not finite: ({}, {}, {})", k + 1, v.x, v.y, v.z)))
        }
    }
}

/// Two finite numbers.
pub fn finite_pair<'de, D: Deserializer<'de>>(d: D) -> Result<(f64, f64), D::Error> {
    let (a, b) = <(f64, f64)>::deserialize(d)?;
    if a.is_finite() && b.is_finite() {
        Ok((a, b))
    } else {
        Err(serde::de::Error::custom(format!("expected two finite numbers, found ({a}, {b})")))
    }
}

/// An optional pair of directions: two vectors with finite components, neither zero nor
/// parallel to the other (the axes of a lattice).
pub fn axes_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<(DVec3, DVec3)>, D::Error> {
    let (a, b) = <(DVec3, DVec3)>::deserialize(d)?;
    if !(a.is_finite() && b.is_finite()) {
        return Err(serde::de::Error::custom("expected two directions with finite components"));
    }
    if a.length() == 0.0 || a.normalize().cross(b).length() <= 1e-9 * b.length() {
        return Err(serde::de::Error::custom(format!(
            "the axes ({}, {}, {}) and ({}, {}, {}) must be two non-zero, non-parallel directions",
            a.x, a.y, a.z, b.x, b.y, b.z
        )));
    }
    Ok(Some((a, b)))
}

/// A positive finite number.
pub fn positive<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!("expected a positive number, found {v}")))
    }
}

/// An optional positive finite number.
pub fn positive_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    positive(d).map(Some)
}

/// A finite number ≥ 0.
pub fn non_negative<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v >= 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!("expected a number ≥ 0, found {v}")))
    }
}

/// A list of finite numbers ≥ 0 (times of a run; the error names the entry).
pub fn non_negative_list<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    let list = Vec::<f64>::deserialize(d)?;
    match list.iter().position(|v| !(*v >= 0.0 && v.is_finite())) {
        None => Ok(list),
        Some(k) => Err(serde::de::Error::custom(format!("entry {} of the list is {}: expected a number ≥ 0", k + 1, list[k]))),
    }
}

/// A number in [0, 1].
pub fn unit_interval<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!("expected a number in [0, 1], found {v}")))
    }
}

/// Default of a scale factor: 1.
pub fn one() -> f64 {
    1.0
}
