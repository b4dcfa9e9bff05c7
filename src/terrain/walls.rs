//! Wall segments, the solid they bound, and distance queries.
//!
//! The solid is the union of the ground below the profile (Eq. 24) and of each structure's
//! convex polygon. Its exposed boundary is cut into straight segments, each tagged with the
//! wall it belongs to (terrain, a weir, an end wall): terrain segments that lie inside a
//! structure are removed, and structure edges that lie underground are clipped at the ground,
//! so that at the foot of a weir the two walls meet in one concave corner and no wall is
//! counted twice. Every segment's normal points out of the solid, into the flow.

use serde::{Deserialize, Serialize};

use super::profile::Profile;
use crate::math::{Real, Vec2, vec2};

/// Tangential reaction of a wall (a property of each wall, Lachamp et al. use none).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "kind",
    rename_all = "snake_case",
    deny_unknown_fields,
    try_from = "FrictionTable"
)]
pub enum BedFriction {
    /// Frictionless: the wall pushes along its normal only (the founding paper).
    None,
    /// Coulomb friction: the tangential reaction is at most tan δ times the normal one and
    /// never reverses the tangential velocity.
    Coulomb {
        /// Bed friction angle δ (degrees).
        angle: Real,
    },
    /// No slip: particles within one particle spacing of the wall lose their tangential
    /// velocity each step (a rough bed).
    NoSlip,
    /// Voellmy (1955), the basal law of RAMMS and AvaFrame: τ_b = μ σₙ + ρ g u²/ξ. The dry
    /// part acts as Coulomb's with tan δ = μ; the velocity-squared part is a stress on the
    /// bed, carried by the particles within one spacing of it, each standing for Δx of bed:
    /// a deceleration g u_t²/(ξ Δx) of its tangential velocity, applied implicitly.
    Voellmy {
        /// Dry-friction coefficient μ (dimensionless).
        mu: Real,
        /// Turbulent friction coefficient ξ (m/s²).
        xi: Real,
    },
    /// Pouliquen & Forterre (2002)'s basal friction of a dense granular layer, for the
    /// depth-averaged model: μ(h, Fr) = tan δ₁ + (tan δ₂ − tan δ₁)/(β h/(L Fr) + 1) for
    /// Fr = |u|/√(g h cos θ) ≥ β, and μ(h, β) below (the h_stop law, without the start
    /// hysteresis). Scenarios refuse it in the slice, which has no column depth to evaluate it
    /// at the bed; a wall built with it directly acts as Coulomb with tan δ₁, the law's limit
    /// for a deep flow.
    Pouliquen {
        /// Angle δ₁ below which no layer flows (degrees).
        delta1: Real,
        /// Angle δ₂ above which every layer accelerates (degrees).
        delta2: Real,
        /// β of the flow rule u/√(g h) = β h/h_stop (dimensionless; 0.136 for glass beads).
        beta: Real,
        /// L, the length of the h_stop law h_stop = L (tan δ₂ − tan θ)/(tan θ − tan δ₁) (m;
        /// a few grain diameters).
        length: Real,
    },
}

/// A friction table as written. Read through this rather than by serde's tag alone, which
/// lets a kind without parameters (`none`, `no_slip`) take any key silently: an `angle` on a
/// frictionless bed would be dropped without a word.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FrictionTable {
    kind: String,
    angle: Option<Real>,
    mu: Option<Real>,
    xi: Option<Real>,
    delta1: Option<Real>,
    delta2: Option<Real>,
    beta: Option<Real>,
    length: Option<Real>,
}

impl TryFrom<FrictionTable> for BedFriction {
    type Error = String;

    fn try_from(t: FrictionTable) -> Result<Self, String> {
        let pouliquen = [t.delta1, t.delta2, t.beta, t.length];
        if t.kind == "pouliquen" {
            return match (pouliquen, t.angle, t.mu, t.xi) {
                ([Some(delta1), Some(delta2), Some(beta), Some(length)], None, None, None) => {
                    Ok(Self::Pouliquen {
                        delta1,
                        delta2,
                        beta,
                        length,
                    })
                }
                ([_, _, _, _], None, None, None) => Err(
                    "kind = \"pouliquen\" needs `delta1` and `delta2` (degrees), `beta` (dimensionless) and `length` (m)"
                        .into(),
                ),
                _ => Err(
                    "kind = \"pouliquen\" takes `delta1`, `delta2`, `beta` and `length`, not `angle`, `mu` or `xi`"
                        .into(),
                ),
            };
        }
        if pouliquen.iter().any(Option::is_some) {
            return Err(format!(
                "kind = \"{}\" takes no `delta1`, `delta2`, `beta` or `length` (only \"pouliquen\" has them)",
                t.kind
            ));
        }
        if t.kind == "voellmy" {
            return match (t.mu, t.xi, t.angle) {
                (Some(mu), Some(xi), None) => Ok(Self::Voellmy { mu, xi }),
                (_, _, Some(_)) => {
                    Err("kind = \"voellmy\" takes `mu` and `xi`, not `angle` (μ = tan δ)".into())
                }
                _ => Err("kind = \"voellmy\" needs `mu` (dimensionless) and `xi` (m/s²)".into()),
            };
        }
        if t.mu.is_some() || t.xi.is_some() {
            return Err(format!(
                "kind = \"{}\" takes no `mu` or `xi` (only \"voellmy\" has them)",
                t.kind
            ));
        }
        match (t.kind.as_str(), t.angle) {
            ("coulomb", Some(angle)) => Ok(Self::Coulomb { angle }),
            ("coulomb", None) => Err("kind = \"coulomb\" needs `angle` (degrees)".into()),
            (kind @ ("none" | "no_slip"), Some(_)) => Err(format!(
                "kind = \"{kind}\" takes no `angle` (only \"coulomb\" has a friction angle)"
            )),
            ("none", None) => Ok(Self::None),
            ("no_slip", None) => Ok(Self::NoSlip),
            (other, _) => Err(format!(
                "unknown friction kind `{other}`, expected \"none\", \"coulomb\", \"voellmy\", \"pouliquen\" or \"no_slip\""
            )),
        }
    }
}

/// What a wall segment belongs to.
#[derive(Clone, Debug, PartialEq)]
pub struct WallOwner {
    /// Name used in messages and outputs: `terrain`, the structure's name, `upstream end wall`.
    pub name: String,
    /// Tangential behaviour of this wall.
    pub friction: BedFriction,
}

/// A straight wall segment from `a` to `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Start point (m).
    pub a: Vec2,
    /// End point (m).
    pub b: Vec2,
    /// Unit tangent from a to b.
    pub t: Vec2,
    /// Unit normal, out of the solid.
    pub n: Vec2,
    /// Length (m).
    pub len: Real,
    /// Index into [`Walls::owners`].
    pub owner: u16,
    /// How far the solid behind this segment is taken to continue past `a` and past `b`
    /// (m): at a concave corner one of the two walls continues under the other, so that the
    /// wedge behind the corner is filled once (see [`Walls::build`]).
    pub extend: [Real; 2],
}

impl Segment {
    fn new(a: Vec2, b: Vec2, n: Vec2, owner: u16) -> Self {
        let len = (b - a).norm();
        Self {
            a,
            b,
            t: (b - a) / len,
            n,
            len,
            owner,
            extend: [0.0, 0.0],
        }
    }

    /// Closest point of the segment to `p`.
    #[inline]
    pub fn closest_point(&self, p: Vec2) -> Vec2 {
        let t = (p - self.a).dot(&self.t).clamp(0.0, self.len);
        self.a + self.t * t
    }
}

/// A convex polygon, vertices counter-clockwise.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvexPolygon {
    /// Vertices (m), counter-clockwise.
    pub vertices: Vec<Vec2>,
}

impl ConvexPolygon {
    /// Whether `p` is strictly inside.
    pub fn contains(&self, p: Vec2) -> bool {
        let n = self.vertices.len();
        (0..n).all(|i| {
            let (a, b) = (self.vertices[i], self.vertices[(i + 1) % n]);
            cross(b - a, p - a) > 0.0
        })
    }

    /// The parameter interval [t_in, t_out] of the segment a + t (b − a), t ∈ [0, 1], that lies
    /// inside (Cyrus–Beck clipping); `None` if it misses.
    fn clip(&self, a: Vec2, b: Vec2) -> Option<(Real, Real)> {
        let (mut t0, mut t1) = (0.0, 1.0);
        let d = b - a;
        let n = self.vertices.len();
        for i in 0..n {
            let (p, q) = (self.vertices[i], self.vertices[(i + 1) % n]);
            // Inside when cross(q − p, x − p) > 0.
            let num = cross(q - p, a - p);
            let den = cross(q - p, d);
            if den.abs() < 1e-300 {
                if num <= 0.0 {
                    return None;
                }
            } else {
                let t = -num / den;
                if den > 0.0 {
                    t0 = Real::max(t0, t);
                } else {
                    t1 = Real::min(t1, t);
                }
            }
            if t0 >= t1 {
                return None;
            }
        }
        Some((t0, t1))
    }
}

#[inline]
fn cross(a: Vec2, b: Vec2) -> Real {
    a.x * b.y - a.y * b.x
}

/// The result of a closest-wall query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Closest {
    /// Closest point on the walls.
    pub point: Vec2,
    /// Distance to it (m), never negative.
    pub distance: Real,
    /// Segment holding it.
    pub segment: u32,
}

/// All walls of a scene.
#[derive(Clone, Debug)]
pub struct Walls {
    /// Exposed wall segments.
    pub segments: Vec<Segment>,
    /// What each owner index names.
    pub owners: Vec<WallOwner>,
    profile: Profile,
    polygons: Vec<ConvexPolygon>,
    index: SegmentIndex,
}

/// Segments binned by x: each bin lists the segments that come within the query radius of it.
#[derive(Clone, Debug, Default)]
struct SegmentIndex {
    x0: Real,
    width: Real,
    bins: Vec<Vec<u32>>,
}

/// Below this length a clipped piece of wall is dropped (m).
const MIN_SEGMENT: Real = 1e-9;

impl Walls {
    /// Builds the walls of a scene: the profile (terrain owner 0 with `terrain_friction`) and
    /// structure polygons, each with its owner. `query_radius` (m) is the largest distance at
    /// which callers ask for walls (the kernel support 2h).
    pub fn build(
        profile: &Profile,
        terrain_friction: BedFriction,
        structures: &[(WallOwner, ConvexPolygon)],
        query_radius: Real,
    ) -> Self {
        let mut owners = vec![WallOwner {
            name: "terrain".into(),
            friction: terrain_friction,
        }];
        let polygons: Vec<ConvexPolygon> = structures.iter().map(|s| s.1.clone()).collect();
        let mut segments = Vec::new();
        // Terrain segments, less the parts inside structures.
        for i in 0..profile.segments() {
            let (a, b) = (profile.vertex(i), profile.vertex(i + 1));
            let d = b - a;
            let n = vec2(-d.y, d.x).normalize();
            let mut keep = vec![(0.0, 1.0)];
            for poly in &polygons {
                if let Some((t_in, t_out)) = poly.clip(a, b) {
                    keep = subtract(&keep, t_in, t_out);
                }
            }
            for (t0, t1) in keep {
                let (p, q) = (a + d * t0, a + d * t1);
                if (q - p).norm() > MIN_SEGMENT {
                    segments.push(Segment::new(p, q, n, 0));
                }
            }
        }
        // Structure edges, less what lies underground or inside another structure.
        for (k, (owner, poly)) in structures.iter().enumerate() {
            owners.push(owner.clone());
            let owner_index = (k + 1) as u16;
            let nv = poly.vertices.len();
            for e in 0..nv {
                let (a, b) = (poly.vertices[e], poly.vertices[(e + 1) % nv]);
                let d = b - a;
                let n = vec2(d.y, -d.x).normalize();
                let mut keep = above_ground(profile, a, b);
                for (j, other) in polygons.iter().enumerate() {
                    if j != k
                        && let Some((t_in, t_out)) = other.clip(a, b)
                    {
                        keep = subtract(&keep, t_in, t_out);
                    }
                }
                for (t0, t1) in keep {
                    let (p, q) = (a + d * t0, a + d * t1);
                    if (q - p).norm() > MIN_SEGMENT {
                        segments.push(Segment::new(p, q, n, owner_index));
                    }
                }
            }
        }
        extend_at_concave_corners(&mut segments, query_radius);
        let index = SegmentIndex::build(&segments, query_radius);
        Self {
            segments,
            owners,
            profile: profile.clone(),
            polygons,
            index,
        }
    }

    /// The terrain profile these walls stand on.
    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// Indices of the segments that may lie within the query radius of `p` (a superset).
    #[inline]
    pub fn near(&self, p: Vec2) -> &[u32] {
        self.index.near(p.x)
    }

    /// Whether `p` is inside the solid (under the ground or inside a structure).
    pub fn inside_solid(&self, p: Vec2) -> bool {
        if let Some(z) = self.profile.z_at(p.x)
            && p.y < z
        {
            return true;
        }
        self.polygons.iter().any(|poly| poly.contains(p))
    }

    /// The closest wall point among the segments near `p`, if any lies within the query
    /// radius.
    pub fn closest_near(&self, p: Vec2) -> Option<Closest> {
        closest_among(&self.segments, self.near(p).iter().copied(), p)
    }

    /// The closest wall point over every segment (brute force: the test oracle).
    pub fn closest_brute_force(&self, p: Vec2) -> Option<Closest> {
        closest_among(&self.segments, 0..self.segments.len() as u32, p)
    }

    /// Signed distance from `p` to the walls (m): negative inside the solid.
    pub fn signed_distance(&self, p: Vec2) -> Real {
        let c = self
            .closest_near(p)
            .or_else(|| self.closest_brute_force(p))
            .map(|c| c.distance)
            .unwrap_or(Real::INFINITY);
        if self.inside_solid(p) { -c } else { c }
    }
}

fn closest_among(
    segments: &[Segment],
    candidates: impl Iterator<Item = u32>,
    p: Vec2,
) -> Option<Closest> {
    let mut best: Option<Closest> = None;
    for k in candidates {
        let point = segments[k as usize].closest_point(p);
        let distance = (p - point).norm();
        if best.is_none_or(|b| distance < b.distance) {
            best = Some(Closest {
                point,
                distance,
                segment: k,
            });
        }
    }
    best
}

/// At a concave corner (the foot of a weir, the corner of a tank) the solid behind the two
/// walls is more than the two strips straight behind them: the wedge between the strips
/// belongs to neither. The first of the two segments is continued past the corner by
/// `radius · α/90°` (α the turn angle, capped at 90°): fully at a right angle, where the
/// continuation fills the wedge exactly, and not at all where the terrain merely bends.
fn extend_at_concave_corners(segments: &mut [Segment], radius: Real) {
    let tol = 1e-9;
    let n = segments.len();
    for i in 0..n {
        for end in 0..2 {
            let a = segments[i];
            let (v, out_dir) = if end == 0 { (a.a, -a.t) } else { (a.b, a.t) };
            for j in i + 1..n {
                let b = segments[j];
                let far = if (b.a - v).norm() < tol {
                    b.b
                } else if (b.b - v).norm() < tol {
                    b.a
                } else {
                    continue;
                };
                let dir = (far - v).normalize();
                if dir.dot(&a.n) <= 0.0 {
                    continue; // convex or straight
                }
                let alpha = out_dir
                    .dot(&dir)
                    .clamp(-1.0, 1.0)
                    .acos()
                    .to_degrees()
                    .min(90.0);
                segments[i].extend[end] = segments[i].extend[end].max(radius * alpha / 90.0);
            }
        }
    }
}

/// `keep` (sorted disjoint intervals of [0, 1]) less [a, b].
fn subtract(keep: &[(Real, Real)], a: Real, b: Real) -> Vec<(Real, Real)> {
    let mut out = Vec::new();
    for &(p, q) in keep {
        if b <= p || a >= q {
            out.push((p, q));
            continue;
        }
        if a > p {
            out.push((p, a));
        }
        if b < q {
            out.push((b, q));
        }
    }
    out
}

/// Parameter intervals of the segment a + t (b − a) that lie on or above the ground. Where the
/// segment is outside the profile's s-range there is no ground.
fn above_ground(profile: &Profile, a: Vec2, b: Vec2) -> Vec<(Real, Real)> {
    let d = b - a;
    // Break points: the ends and every profile vertex crossed in x.
    let mut ts = vec![0.0, 1.0];
    if d.x.abs() > 0.0 {
        for &s in &profile.s {
            let t = (s - a.x) / d.x;
            if t > 0.0 && t < 1.0 {
                ts.push(t);
            }
        }
    }
    ts.sort_by(|p, q| p.total_cmp(q));
    let height = |t: Real| {
        let p = a + d * t;
        profile.z_at(p.x).map(|z| p.y - z)
    };
    let mut keep: Vec<(Real, Real)> = Vec::new();
    let mut push = |t0: Real, t1: Real| {
        if t1 <= t0 {
            return;
        }
        match keep.last_mut() {
            Some(last) if (last.1 - t0).abs() < 1e-15 => last.1 = t1,
            _ => keep.push((t0, t1)),
        }
    };
    for w in ts.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        let tm = 0.5 * (t0 + t1);
        match (height(t0), height(t1), height(tm)) {
            (Some(g0), Some(g1), _) => {
                // Height above ground is linear on this piece.
                if g0 >= 0.0 && g1 >= 0.0 {
                    push(t0, t1);
                } else if g0 < 0.0 && g1 < 0.0 {
                } else {
                    let tr = t0 + (t1 - t0) * g0 / (g0 - g1);
                    if g0 >= 0.0 {
                        push(t0, tr)
                    } else {
                        push(tr, t1)
                    }
                }
            }
            (_, _, None) => push(t0, t1),
            (_, _, Some(gm)) => {
                if gm >= 0.0 {
                    push(t0, t1)
                }
            }
        }
    }
    keep
}

impl SegmentIndex {
    fn build(segments: &[Segment], radius: Real) -> Self {
        let width = radius.max(1e-12);
        let (mut lo, mut hi) = (Real::INFINITY, Real::NEG_INFINITY);
        for s in segments {
            lo = lo.min(s.a.x.min(s.b.x));
            hi = hi.max(s.a.x.max(s.b.x));
        }
        if segments.is_empty() {
            return Self::default();
        }
        let x0 = lo - radius;
        let count = (((hi + radius - x0) / width) as usize) + 1;
        let mut bins = vec![Vec::new(); count];
        for (k, s) in segments.iter().enumerate() {
            let a = ((s.a.x.min(s.b.x) - radius - x0) / width).floor().max(0.0) as usize;
            let b = (((s.a.x.max(s.b.x) + radius - x0) / width) as usize).min(count - 1);
            for bin in &mut bins[a..=b] {
                bin.push(k as u32);
            }
        }
        Self { x0, width, bins }
    }

    #[inline]
    fn near(&self, x: Real) -> &[u32] {
        let f = (x - self.x0) / self.width;
        if f.is_nan() || f < 0.0 || f as usize >= self.bins.len() {
            return &[];
        }
        &self.bins[f as usize]
    }
}
