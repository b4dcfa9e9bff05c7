//! `envelopes.csv`: largest speed and flow depth along the path over the run.

use std::fmt::Write as _;
use std::path::Path;

use super::OutputError;
use crate::measure::envelope::Envelopes;
use crate::measure::flow::MATERIAL_NEIGHBOURS;

/// Writes one row per chainage bin.
pub fn write(path: &Path, e: &Envelopes) -> Result<(), OutputError> {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# talus envelopes over the whole run, at every output time, of material particles (at least {MATERIAL_NEIGHBOURS} neighbours within 2h)"
    );
    let _ = writeln!(s, "# s_m: centre of a chainage bin {} m wide (m)", e.ds);
    let _ = writeln!(
        s,
        "# max_speed_m_s: largest particle speed seen in the bin (m/s); 0 where no material passed"
    );
    let _ = writeln!(
        s,
        "# max_depth_m: largest flow depth normal to the bed seen in the bin: height of a particle centre above the bed, normal to it, plus half a particle spacing (m); 0 where no material passed"
    );
    s.push_str("s_m,max_speed_m_s,max_depth_m\n");
    for k in 0..e.max_speed.len() {
        let _ = writeln!(s, "{},{},{}", e.s(k), e.max_speed[k], e.max_depth[k]);
    }
    super::atomic::write(path, s)
}
