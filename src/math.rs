//! Scalar and vector aliases used everywhere (SI units: m, s, kg, Pa).
//!
//! The simulation plane is vertical: `x` is the horizontal chainage along the path, `z` (stored
//! as the vector's second component, `.y`) is the elevation. Gravity points to −z.

/// Floating-point type of every physical quantity.
pub type Real = f64;
/// A point or vector in the vertical plane: `(x, z)`.
pub type Vec2 = nalgebra::Vector2<Real>;
/// A 2×2 tensor (strain rate, stress).
pub type Mat2 = nalgebra::Matrix2<Real>;

/// Shorthand constructor for [`Vec2`].
#[inline]
pub fn vec2(x: Real, z: Real) -> Vec2 {
    Vec2::new(x, z)
}

/// Degrees to radians.
#[inline]
pub fn deg(angle_deg: Real) -> Real {
    angle_deg.to_radians()
}

/// Reads a number that JSON may hold as `null`: serde_json writes a non-finite number (an
/// inviscid material's infinite viscous limit, an undefined k) as `null`, read back as NaN.
pub fn real_from_json<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Real, D::Error> {
    Ok(<Option<Real> as serde::Deserialize>::deserialize(d)?.unwrap_or(Real::NAN))
}
