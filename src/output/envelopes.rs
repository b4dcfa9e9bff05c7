//! `envelopes.csv`: the largest pressure, speeds and flow depth along the path over the run,
//! with each bin's place on the map when the terrain has map coordinates: the along-path
//! table of hazard analysis (s, x, y, z, pressure, speed, depth).

use std::fmt::Write as _;
use std::path::Path;

use super::OutputError;
use crate::measure::envelope::Envelopes;
use crate::measure::flow::MATERIAL_NEIGHBOURS;
use crate::terrain::map::MapPath;
use crate::terrain::profile::Profile;

/// The file's name in the run directory.
pub const FILE: &str = "envelopes.csv";

/// What the envelopes were made from, for the file's header: one line each.
pub struct Definitions {
    /// Of what and when the envelopes were taken.
    pub source: String,
    /// `max_mean_speed_m_s`.
    pub mean_speed: String,
    /// `max_speed_m_s`.
    pub speed: String,
    /// `max_depth_m`.
    pub depth: String,
}

impl Definitions {
    /// The vertical slice's.
    pub fn slice() -> Self {
        Self {
            source: format!(
                "over the whole run, at every output time, of material particles (at least {MATERIAL_NEIGHBOURS} neighbours within 2h)"
            ),
            mean_speed: "largest depth-averaged speed seen in the bin: |sum m_i u_i| / sum m_i over its material particles at one instant (m/s); 0 where no material passed".into(),
            speed: "largest particle speed seen in the bin (m/s); 0 where no material passed".into(),
            depth: "largest flow depth normal to the bed seen in the bin: height of a particle centre above the bed, normal to it, plus half a particle spacing (m); 0 where no material passed".into(),
        }
    }
}

/// Writes one row per chainage bin of `e` on `profile`; the `x_m` and `y_m` columns when
/// `map` places the path on the map.
pub fn write(
    path: &Path,
    e: &Envelopes,
    profile: &Profile,
    map: Option<&MapPath>,
) -> Result<(), OutputError> {
    write_defined(path, e, profile, map, &Definitions::slice())
}

/// As [`write()`], with the header's definitions `d` of a model other than the slice.
pub fn write_defined(
    path: &Path,
    e: &Envelopes,
    profile: &Profile,
    map: Option<&MapPath>,
    d: &Definitions,
) -> Result<(), OutputError> {
    let mut s = String::new();
    let _ = writeln!(s, "# talus envelopes {}", d.source);
    let _ = writeln!(
        s,
        "# s_m: centre of a chainage bin {} m wide (of its part on the profile, for the last) (m)",
        e.ds
    );
    if let Some(m) = map {
        let crs = m.epsg.map_or(
            "a reference system the terrain files do not name".into(),
            |c| format!("EPSG:{c}"),
        );
        let _ = writeln!(
            s,
            "# x_m: map x (easting) of the bin centre on the flow path, in {crs} (m)"
        );
        let _ = writeln!(s, "# y_m: map y (northing) of the bin centre, likewise (m)");
    }
    let _ = writeln!(s, "# z_m: ground elevation of the profile there (m)");
    let _ = writeln!(
        s,
        "# max_pressure_kpa: largest impact pressure rho*u_mean^2 seen in the bin (kPa), rho = {} kg/m^3 (material.density) and u_mean the depth-averaged speed at the same instant; 0 where no material passed",
        e.density
    );
    let _ = writeln!(s, "# max_mean_speed_m_s: {}", d.mean_speed);
    let _ = writeln!(s, "# max_speed_m_s: {}", d.speed);
    let _ = writeln!(s, "# max_depth_m: {}", d.depth);
    let map_columns = if map.is_some() { "x_m,y_m," } else { "" };
    let _ = writeln!(
        s,
        "s_m,{map_columns}z_m,max_pressure_kpa,max_mean_speed_m_s,max_speed_m_s,max_depth_m"
    );
    for k in 0..e.max_speed.len() {
        let at = e.s(k);
        let _ = write!(s, "{at},");
        if let Some(m) = map {
            // Every bin centre lies on the profile, and the map path spans the profile.
            let (x, y) = m.at(at).unwrap_or((f64::NAN, f64::NAN));
            let _ = write!(s, "{x},{y},");
        }
        let z = profile.z_at(at).unwrap_or(f64::NAN);
        let _ = writeln!(
            s,
            "{z},{},{},{},{}",
            e.max_pressure[k] / 1e3,
            e.max_mean_speed[k],
            e.max_speed[k],
            e.max_depth[k]
        );
    }
    super::atomic::write(path, s)
}
