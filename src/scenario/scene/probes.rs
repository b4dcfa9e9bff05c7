//! Each structure's probe: where the approaching flow is measured, upstream of the
//! structure's zone of influence.

use super::Source;
use crate::math::Real;
use crate::scenario::ScenarioError;
use crate::scenario::schema::Scenario;
use crate::sph::inflow::Inflow;

/// The first chainage a probe may use: a kernel support `support` (m) clear of the start `s0`
/// (m) of the particles' range, or of the inlet's buffer when there is one.
pub(super) fn floor(s0: Real, inflow: Option<&Inflow>, support: Real) -> Real {
    inflow.map_or(s0, |f| f.origin.x + f.length() * f.along.x) + support
}

/// Sets each structure's `probe_distance`: 20 structure heights upstream by default, no
/// farther than `probe_floor` (m); a distance given beyond it, or no room at all, is an error.
pub(super) fn place(
    scenario: &mut Scenario,
    probe_floor: Real,
    src: Source,
) -> Result<(), ScenarioError> {
    for (k, st) in scenario.structures.iter_mut().enumerate() {
        let room = st.s - probe_floor;
        let d = match st.probe_distance {
            Some(d) if d > room => {
                return Err(src.invalid(format!(
                    "structure[{}].probe_distance = {d} m puts the probe at s = {:.4} m, upstream of the first chainage a probe may use, {probe_floor:.4} m (a kernel support clear of the profile's start or the inlet)",
                    k + 1,
                    st.s - d
                )));
            }
            Some(d) => d,
            None => (20.0 * st.height).min(room),
        };
        if d <= 0.0 {
            return Err(src.invalid(format!(
                "structure[{}] at s = {} m leaves no room upstream for its probe (the first chainage a probe may use is {probe_floor:.4} m)",
                k + 1,
                st.s
            )));
        }
        st.probe_distance = Some(d);
    }
    Ok(())
}
