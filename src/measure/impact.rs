//! The load of the flow on each structure (and end wall).

use serde::{Deserialize, Serialize};

use crate::math::{Real, Vec2};
use crate::sph::Solver;

/// The load on one wall owner at one instant, per metre of width.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StructureLoad {
    /// Owner index (1, 2, … in the order of the scenario's structures, then the end walls).
    pub owner: u16,
    /// Its name.
    pub name: String,
    /// Force of the flow on the wall (N/m): minus the sum over particles of m × the wall
    /// acceleration its segments give them (the wall force of `sph::boundary`).
    pub force: Vec2,
    /// The force along the inward normal of the wall's face that the flow meets (N/m): the
    /// component of `force` along −n, n the outward normal of the owner's most loaded segment.
    pub normal_force: Real,
    /// Particles the wall pushes.
    pub particles: usize,
    /// Pressure on the face along its height (Pa): the normal force of the particles nearest
    /// to each band of the face, one particle spacing Δx wide, divided by Δx; as
    /// (distance along the face from its lower end to the band's centre (m), pressure).
    pub pressure_profile: Vec<(Real, Real)>,
    /// The largest pressure of the profile (Pa); 0 without load.
    pub max_pressure: Real,
}

/// The load on every wall except the terrain (owners 1, 2, …), from the solver's current
/// state. Reads the solver; changes nothing.
pub fn structure_loads(solver: &Solver) -> Vec<StructureLoad> {
    let walls = solver.walls();
    let p = solver.particles();
    let (model, kernel, g) = (solver.wall_model(), solver.kernel(), solver.gravity());
    let pressure = solver.pressure();
    let eos = solver.eos();
    let dx = solver.numerics().dx;
    (1..walls.owners.len() as u16)
        .map(|owner| {
            let mut force = Vec2::zeros();
            let mut particles = 0;
            // Per segment of this owner, the load it carries, to find the face the flow meets.
            let mut by_segment = vec![0.0; walls.segments.len()];
            let mut pushes: Vec<(Vec2, Vec2)> = Vec::new();
            for i in 0..p.len() {
                let c = model.contact_where(walls, kernel, p.x[i], g, |o| o == owner);
                if !c.touches() {
                    continue;
                }
                let pr = pressure
                    .get(i)
                    .copied()
                    .unwrap_or_else(|| eos.pressure(p.rho[i]));
                // The pressure gradient the solver's last force pass measured (zero before
                // the first step, and unless the walls use it).
                let gamma = solver
                    .rates()
                    .get(i)
                    .map_or(Vec2::zeros(), |r| r.pressure_gradient);
                let a = model.acceleration(&c, p.u[i], pr, p.rho[i], p.m[i], gamma);
                if a == Vec2::zeros() {
                    continue;
                }
                force -= a * p.m[i];
                pushes.push((p.x[i], -a * p.m[i]));
                particles += 1;
                if let Some(k) = walls.closest_near(p.x[i]).map(|c| c.segment as usize)
                    && walls.segments[k].owner == owner
                {
                    by_segment[k] += (a * p.m[i]).norm();
                }
            }
            let face_segment = by_segment
                .iter()
                .enumerate()
                .filter(|(k, _)| walls.segments[*k].owner == owner)
                .max_by(|a, b| a.1.total_cmp(b.1))
                .map(|(k, _)| walls.segments[k]);
            let face = face_segment.map_or(Vec2::zeros(), |s| s.n);
            // Pressure along the face, from its lower end up.
            let mut pressure_profile = Vec::new();
            if let Some(seg) = face_segment {
                let (low, dir) = if seg.a.y <= seg.b.y {
                    (seg.a, seg.t)
                } else {
                    (seg.b, -seg.t)
                };
                let band = dx;
                let n_bands = (seg.len / band).ceil().max(1.0) as usize;
                let mut sum = vec![0.0; n_bands];
                for (x, f) in &pushes {
                    let t = (x - low).dot(&dir).clamp(0.0, seg.len);
                    let k = ((t / band) as usize).min(n_bands - 1);
                    sum[k] += -f.dot(&face);
                }
                pressure_profile = sum
                    .iter()
                    .enumerate()
                    .map(|(k, s)| ((k as Real + 0.5) * band, s / band))
                    .collect();
            }
            let max_pressure = pressure_profile.iter().map(|p| p.1).fold(0.0, Real::max);
            StructureLoad {
                owner,
                name: walls.owners[owner as usize].name.clone(),
                force,
                normal_force: -force.dot(&face),
                particles,
                pressure_profile,
                max_pressure,
            }
        })
        .collect()
}
