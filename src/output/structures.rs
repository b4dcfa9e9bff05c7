//! `structures.csv`: the load on each structure and end wall over time.

use super::{FlushedFile, OutputError, Tables};
use crate::math::Real;
use crate::measure::impact::StructureLoad;

/// The file's name in the run directory.
pub const FILE: &str = "structures.csv";

/// Appends one row per output time, flushed at once.
pub struct StructuresWriter {
    out: FlushedFile,
}

impl StructuresWriter {
    /// Creates the file; `names` are the walls in owner order (owner 1 first).
    pub fn create(tables: &Tables, names: &[String]) -> Result<Self, OutputError> {
        let mut head = String::from(
            "# talus loads on structures and end walls, per metre of width\n# force of the flow on the wall = minus the sum over particles of m × the acceleration the wall's segments give them (the wall force of the solver)\n# t_s: simulated time (s)\n",
        );
        for (k, name) in names.iter().enumerate() {
            let w = k + 1;
            head.push_str(&format!(
                "# w{w} is `{name}`: w{w}_fx_N_per_m, w{w}_fz_N_per_m the force along s and z (N/m); w{w}_normal_N_per_m its component into the face the flow meets (N/m); w{w}_particles the particles it pushes; w{w}_pmax_Pa the largest pressure on the face, over bands one particle spacing high (normal force of the particles nearest each band / band height, Pa)\n"
            ));
        }
        head.push_str("t_s");
        for k in 1..=names.len() {
            head.push_str(&format!(
                ",w{k}_fx_N_per_m,w{k}_fz_N_per_m,w{k}_normal_N_per_m,w{k}_particles,w{k}_pmax_Pa"
            ));
        }
        head.push('\n');
        Ok(Self {
            out: FlushedFile::open(tables, FILE, &head)?,
        })
    }

    /// Appends the loads at time `t` (s).
    pub fn append(&mut self, t: Real, loads: &[StructureLoad]) -> Result<(), OutputError> {
        let mut row = format!("{t}");
        for l in loads {
            row.push_str(&format!(
                ",{},{},{},{},{}",
                l.force.x, l.force.y, l.normal_force, l.particles, l.max_pressure
            ));
        }
        row.push('\n');
        self.write(&row)
    }

    fn write(&mut self, s: &str) -> Result<(), OutputError> {
        self.out.write(s)
    }
}
