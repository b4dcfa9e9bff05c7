//! The checks the schema alone cannot make: ranges, keys that go together, one of several
//! ways to give a thing. One function per table, called in the order the reference lists them;
//! every message names the key, the value and what was expected.

use super::{
    ChannelConfig, EndCondition, InflowConfig, PeriodicConfig, Release, Runs, Scenario, Station,
    Structure, TerrainConfig,
};
use crate::math::Real;
use crate::terrain::walls::BedFriction;

/// The name of the station a hand-over places at the kept start, where it records the
/// approach's hydrograph.
pub const HAND_OVER_STATION: &str = "hand-over";

impl Scenario {
    /// Checks every value that the schema alone cannot; the message names the key.
    pub fn validate(&self) -> Result<(), String> {
        let runs = self.runs()?;
        check_terrain(&self.terrain)?;
        positive("material.density", self.material.density)?;
        match (&self.material.rheology, runs) {
            (Some(r), _) => r.validate()?,
            (None, Runs::Slice | Runs::HandOver) => {
                return Err("material.rheology: required by the slice model".into());
            }
            (None, Runs::DepthAveraged) => {}
        }
        check_friction("bed.friction", &self.bed.friction)?;
        if runs != Runs::DepthAveraged && matches!(self.bed.friction, BedFriction::Pouliquen { .. })
        {
            return Err(
                "bed.friction: kind = \"pouliquen\" is the depth-averaged model's basal law (it needs the column's depth); in the slice give `coulomb` or `voellmy`, or the μ(I) rheology (material.rheology = { kind = \"mu_i\" })"
                    .into(),
            );
        }
        if let Some(n) = &self.numerics {
            n.validate()?;
        }
        if let Some(d) = &self.depth_averaged {
            d.validate()?;
            if let Some(n) = &self.numerics
                && n.gravity != d.gravity
            {
                return Err(format!(
                    "depth_averaged.gravity = {} m/s² disagrees with numerics.gravity = {} m/s²: both models run in one gravity",
                    d.gravity, n.gravity
                ));
            }
        }
        if runs == Runs::DepthAveraged {
            self.check_depth_averaged()?;
        }
        if runs == Runs::HandOver {
            self.check_hand_over()?;
        }
        if self.releases.is_empty() && self.inflow.is_none() {
            return Err("expected at least one [[release]] block or an [inflow]".into());
        }
        if let Some(f) = &self.inflow {
            check_inflow(f)?;
        }
        for (k, st) in self.stations.iter().enumerate() {
            check_station(&format!("station[{}]", k + 1), st, runs)?;
        }
        if let Some(v) = self.measure.rest_speed {
            positive("measure.rest_speed", v)?;
        }
        if let Some(c) = &self.channel {
            check_channel(c)?;
        }
        if let Some(p) = &self.periodic {
            self.check_periodic(p)?;
        }
        for (k, r) in self.releases.iter().enumerate() {
            self.check_release(&format!("release[{}]", k + 1), r)?;
        }
        for (k, s) in self.structures.iter().enumerate() {
            check_structure(&format!("structure[{}]", k + 1), s)?;
        }
        check_end(&self.end)?;
        positive("output.interval", self.output.interval)?;
        for (k, &p) in self.output.pressure_thresholds_kpa.iter().enumerate() {
            positive(&format!("output.pressure_thresholds_kpa[{}]", k + 1), p)?;
        }
        // The steady check compares output times a window apart; a window shorter than the
        // interval compares a row with itself's neighbour and can declare steady flow at once.
        if let Some(w) = self.end.steady_window
            && w < self.output.interval
        {
            return Err(format!(
                "end.steady_window = {w} s is shorter than output.interval = {} s: steady flow is judged between output times, so the window must hold at least one interval",
                self.output.interval
            ));
        }
        self.guards.validate()?;
        Ok(())
    }

    /// What the depth-averaged model has no form for is refused, not dropped: a key that
    /// would do nothing is named.
    fn check_depth_averaged(&self) -> Result<(), String> {
        let model = "the depth-averaged model";
        if self.bed.friction == BedFriction::NoSlip {
            return Err(format!(
                "bed.friction: kind = \"no_slip\" has no form in {model}; give `none`, `coulomb` or `voellmy`"
            ));
        }
        let refused: [(&str, bool, &str); 6] = [
            (
                "inflow",
                self.inflow.is_some(),
                "it starts from release blocks",
            ),
            (
                "periodic",
                self.periodic.is_some(),
                "it runs on the profile as given",
            ),
            (
                "channel",
                self.channel.is_some(),
                "its channel is depth_averaged.width, without side-wall friction",
            ),
            (
                "structure",
                !self.structures.is_empty(),
                "what a structure sees needs the slice (model = \"slice\")",
            ),
            (
                "terrain.upstream_wall",
                self.terrain.upstream_wall.is_some(),
                "its ends are open",
            ),
            (
                "terrain.downstream_wall",
                self.terrain.downstream_wall.is_some(),
                "its ends are open",
            ),
        ];
        for (key, given, why) in refused {
            if given {
                return Err(format!("{key}: not available in {model}: {why}"));
            }
        }
        if self.end.steady_window.is_some() {
            return Err(format!(
                "end.steady_window: not available in {model}; end it at rest (end.rest_speed) or at end.time"
            ));
        }
        if self.measure.rest_speed.is_some() {
            return Err(format!(
                "measure.rest_speed: {model} has no dead zones to measure; end a run at rest with end.rest_speed"
            ));
        }
        let guards = crate::sph::GuardLimits::default();
        for (key, changed) in [
            ("guards.dilation", self.guards.dilation != guards.dilation),
            ("guards.min_fill", self.guards.min_fill != guards.min_fill),
            (
                "guards.max_dilated_fraction",
                self.guards.max_dilated_fraction != guards.max_dilated_fraction,
            ),
        ] {
            if changed {
                return Err(format!(
                    "{key}: not available in {model}: it has no vertical structure, so no interior fill to measure (the dilation guard is the slice's)"
                ));
            }
        }
        Ok(())
    }

    /// A hand-over needs what both of its models need, and makes the slice's inlet itself.
    fn check_hand_over(&self) -> Result<(), String> {
        let model = "a hand-over (model = \"hand_over\")";
        if self.structures.is_empty() {
            return Err(format!(
                "structure: {model} hands the approach over to the slice at a structure; give a [[structure]], or run the depth-averaged model alone (model = \"depth_averaged\")"
            ));
        }
        if self.terrain.keep.is_none() {
            return Err(format!(
                "terrain.keep: {model} runs the slice on the kept part and the depth-averaged model upstream of it; give terrain.keep = [s_from, s_to]"
            ));
        }
        if self.bed.friction == BedFriction::NoSlip {
            return Err(format!(
                "bed.friction: kind = \"no_slip\" has no form in the depth-averaged approach of {model}; give `none`, `coulomb` or `voellmy`"
            ));
        }
        for (key, given, why) in [
            (
                "inflow",
                self.inflow.is_some(),
                "the hand-over makes the slice's inlet from the approach's hydrograph",
            ),
            (
                "periodic",
                self.periodic.is_some(),
                "it runs on the profile as given",
            ),
            (
                "channel",
                self.channel.is_some(),
                "the approach's channel is depth_averaged.width, without side-wall friction",
            ),
            (
                "end.steady_window",
                self.end.steady_window.is_some(),
                "the slice is fed by a hydrograph that changes over time; end it at rest or at end.time",
            ),
        ] {
            if given {
                return Err(format!("{key}: not available in {model}: {why}"));
            }
        }
        if self.releases.is_empty() {
            return Err(format!(
                "release: {model} starts the approach from release blocks; give a [[release]]"
            ));
        }
        if let Some(k) = self
            .stations
            .iter()
            .position(|st| st.name.as_deref() == Some(HAND_OVER_STATION))
        {
            return Err(format!(
                "station[{}].name = \"{HAND_OVER_STATION}\": the name of the station the hand-over places at the kept start; give it another name",
                k + 1
            ));
        }
        Ok(())
    }

    /// A periodic strip is one flat segment with nothing that breaks its periodicity.
    fn check_periodic(&self, p: &PeriodicConfig) -> Result<(), String> {
        if !(p.slope >= 0.0 && p.slope < 90.0) {
            return Err(format!(
                "periodic.slope must be in [0, 90) degrees, got {}",
                p.slope
            ));
        }
        let flat = self
            .terrain
            .points
            .as_ref()
            .is_some_and(|v| v.len() == 2 && v[0][1] == v[1][1]);
        if !flat {
            return Err("periodic: the terrain must be one flat segment, `points = [[s0, z], [s1, z]]`; the slope comes from `periodic.slope`".into());
        }
        if self.terrain.upstream_wall.is_some()
            || self.terrain.downstream_wall.is_some()
            || self.terrain.keep.is_some()
            || !self.structures.is_empty()
            || self.inflow.is_some()
        {
            return Err(
                "periodic: a periodic strip has no end walls, kept range, structures or inflow"
                    .into(),
            );
        }
        Ok(())
    }

    /// A release is a chainage range or, on a DEM terrain, a polygon.
    fn check_release(&self, key: &str, r: &Release) -> Result<(), String> {
        if r.polygon.is_some() {
            if self.terrain.dem.is_none() {
                return Err(format!(
                    "{key}.polygon needs a terrain given by `dem` and `path`"
                ));
            }
            // Missing: the polygon's own `thickness` then, checked when it is read.
            if r.thickness.is_nan() {
                return Ok(());
            }
            return positive(&format!("{key}.thickness"), r.thickness);
        }
        if r.s_start.is_nan() || r.s_end.is_nan() {
            return Err(format!(
                "{key}: expected `s_start` and `s_end` (m), or a release `polygon`"
            ));
        }
        for (name, v) in [("s_start", r.s_start), ("s_end", r.s_end)] {
            if !v.is_finite() {
                return Err(format!(
                    "{key}.{name} must be a finite chainage in m, got {v}"
                ));
            }
        }
        if r.s_end <= r.s_start {
            return Err(format!(
                "{key}: s_end ({} m) must be greater than s_start ({} m)",
                r.s_end, r.s_start
            ));
        }
        positive(&format!("{key}.thickness"), r.thickness)
    }
}

fn check_terrain(t: &TerrainConfig) -> Result<(), String> {
    let given = [
        t.points.is_some(),
        t.csv.is_some(),
        t.dem.is_some() || t.path.is_some(),
    ];
    if given.iter().filter(|g| **g).count() != 1 {
        return Err("terrain: give exactly one of `points = [[s, z], …]`, `csv = \"profile.csv\"`, or `dem = \"dem.asc\"` with `path = \"path.csv\"`".into());
    }
    if t.dem.is_some() != t.path.is_some() {
        return Err("terrain: `dem` and `path` go together".into());
    }
    if t.epsg.is_some() && t.points.is_some() {
        return Err("terrain.epsg: a profile given by `points` has no map coordinates to name the reference system of; give it with `dem` and `path`, or a profile CSV with x_m and y_m columns".into());
    }
    for (key, v) in [
        ("spacing", t.spacing),
        ("simplify_tolerance", t.simplify_tolerance),
        ("upstream_wall", t.upstream_wall),
        ("downstream_wall", t.downstream_wall),
    ] {
        if let Some(v) = v {
            positive(&format!("terrain.{key}"), v)?;
        }
    }
    if let Some([a, b]) = t.keep
        && !(a.is_finite() && b.is_finite() && a < b)
    {
        return Err(format!(
            "terrain.keep = [{a}, {b}]: expected [s_from, s_to] with s_from < s_to (m)"
        ));
    }
    Ok(())
}

fn check_inflow(f: &InflowConfig) -> Result<(), String> {
    if f.hydrograph.is_some() {
        for (key, given) in [
            ("mass_rate", f.mass_rate.is_some()),
            ("total_mass_rate", f.total_mass_rate.is_some()),
            ("width", f.width.is_some()),
            ("thickness", !f.thickness.is_nan()),
        ] {
            if given {
                return Err(format!(
                    "inflow.{key}: give a constant inflow (mass rate and thickness) or a `hydrograph`, not both"
                ));
            }
        }
    } else if f.station.is_some() {
        return Err("inflow.station picks a station of a `hydrograph` file; there is none".into());
    } else if f.hydrograph_start.is_some() {
        return Err(
            "inflow.hydrograph_start is a time of a `hydrograph` file's clock; there is none"
                .into(),
        );
    }
    if let Some(t) = f.hydrograph_start
        && !(t.is_finite() && t >= 0.0)
    {
        return Err(format!(
            "inflow.hydrograph_start must be a time ≥ 0 s, got {t}"
        ));
    }
    match (f.mass_rate, f.total_mass_rate, f.width) {
        _ if f.hydrograph.is_some() => {}
        (Some(q), None, None) => positive("inflow.mass_rate", q)?,
        (None, Some(total), Some(w)) => {
            positive("inflow.total_mass_rate", total)?;
            positive("inflow.width", w)?;
        }
        _ => {
            return Err(
                "inflow: give `mass_rate` (kg/(s·m)), or `total_mass_rate` (kg/s) with `width` (m)"
                    .into(),
            );
        }
    }
    if f.hydrograph.is_none() {
        positive("inflow.thickness", f.thickness)?;
    }
    if let Some(s) = f.s
        && !s.is_finite()
    {
        return Err(format!("inflow.s must be a finite chainage in m, got {s}"));
    }
    if let Some(t) = f.until {
        positive("inflow.until", t)?;
    }
    Ok(())
}

fn check_station(key: &str, st: &Station, runs: Runs) -> Result<(), String> {
    if !st.s.is_finite() {
        return Err(format!(
            "{key}.s must be a finite chainage in m, got {}",
            st.s
        ));
    }
    for t in &st.times {
        if !(t.is_finite() && *t >= 0.0) {
            return Err(format!("{key}.times: expected times ≥ 0 s, got {t}"));
        }
    }
    if let Some([a, b]) = st.window
        && !(a.is_finite() && b.is_finite() && a >= 0.0 && b > a)
    {
        return Err(format!(
            "{key}.window = [{a}, {b}]: expected [t0, t1] with 0 ≤ t0 < t1 (s)"
        ));
    }
    if let Some(w) = st.half_width {
        positive(&format!("{key}.half_width"), w)?;
    }
    if runs == Runs::DepthAveraged {
        // A depth-averaged station records its hydrograph at every output time; it has no
        // velocity profile through the depth to take at times or average over a window.
        for (name, given) in [
            ("times", !st.times.is_empty()),
            ("window", st.window.is_some()),
            ("half_width", st.half_width.is_some()),
        ] {
            if given {
                return Err(format!(
                    "{key}.{name}: the depth-averaged model has no velocity profile through the depth; its station records the hydrograph h, u, q at every output time"
                ));
            }
        }
        return Ok(());
    }
    if st.times.is_empty() && st.window.is_none() {
        return Err(format!(
            "{key}: give `times = [...]` or `window = [t0, t1]`"
        ));
    }
    Ok(())
}

fn check_channel(c: &ChannelConfig) -> Result<(), String> {
    positive("channel.width", c.width)?;
    if let Some(a) = c.wall_friction_angle
        && !(0.0..90.0).contains(&a)
    {
        return Err(format!(
            "channel.wall_friction_angle must be in [0, 90) degrees, got {a}"
        ));
    }
    Ok(())
}

fn check_structure(key: &str, s: &Structure) -> Result<(), String> {
    if !s.s.is_finite() {
        return Err(format!(
            "{key}.s must be a finite chainage in m, got {}",
            s.s
        ));
    }
    positive(&format!("{key}.height"), s.height)?;
    if let Some(w) = s.crest_width {
        positive(&format!("{key}.crest_width"), w)?;
    }
    if !(s.face_angle > 0.0 && s.face_angle <= 90.0) {
        return Err(format!(
            "{key}.face_angle must be in (0, 90] degrees from the bed, got {}",
            s.face_angle
        ));
    }
    if let Some(f) = &s.friction {
        check_friction(&format!("{key}.friction"), f)?;
        if matches!(f, BedFriction::Pouliquen { .. }) {
            return Err(format!(
                "{key}.friction: kind = \"pouliquen\" is the depth-averaged model's basal law; a structure's face takes `none`, `coulomb`, `voellmy` or `no_slip`"
            ));
        }
    }
    if let Some(d) = s.probe_distance {
        positive(&format!("{key}.probe_distance"), d)?;
    }
    if let Some(p) = s.load_threshold {
        positive(&format!("{key}.load_threshold"), p)?;
    }
    if let Some(k) = s.design_k
        && !(k.is_finite() && k >= 0.0)
    {
        return Err(format!("{key}.design_k must be a number ≥ 0, got {k}"));
    }
    positive(&format!("{key}.design_factor"), s.design_factor)?;
    if let Some(b) = s.design_band {
        positive(&format!("{key}.design_band"), b)?;
    }
    if let Some(w) = s.design_window {
        positive(&format!("{key}.design_window"), w)?;
    }
    Ok(())
}

fn check_end(e: &EndCondition) -> Result<(), String> {
    positive("end.time", e.time)?;
    if let Some(v) = e.rest_speed {
        positive("end.rest_speed", v)?;
    }
    if let Some(w) = e.steady_window {
        positive("end.steady_window", w)?;
    }
    positive("end.steady_tolerance", e.steady_tolerance)?;
    if e.min_time.is_nan() || e.min_time < 0.0 {
        return Err(format!("end.min_time must be ≥ 0 s, got {}", e.min_time));
    }
    Ok(())
}

fn positive(key: &str, v: Real) -> Result<(), String> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(format!("{key} must be a positive number, got {v}"))
    }
}

fn check_friction(key: &str, f: &BedFriction) -> Result<(), String> {
    if let BedFriction::Coulomb { angle } = f
        && !(*angle >= 0.0 && *angle < 90.0)
    {
        return Err(format!(
            "{key}.angle must be in [0, 90) degrees, got {angle}"
        ));
    }
    if let BedFriction::Voellmy { mu, xi } = f {
        if !(*mu >= 0.0 && mu.is_finite()) {
            return Err(format!("{key}.mu must be a number ≥ 0, got {mu}"));
        }
        positive(&format!("{key}.xi"), *xi)?;
    }
    if let BedFriction::Pouliquen {
        delta1,
        delta2,
        beta,
        length,
    } = f
    {
        if !(*delta1 >= 0.0 && delta1 < delta2 && *delta2 < 90.0) {
            return Err(format!(
                "{key}: delta1 = {delta1}° and delta2 = {delta2}° must satisfy 0 ≤ delta1 < delta2 < 90"
            ));
        }
        positive(&format!("{key}.beta"), *beta)?;
        positive(&format!("{key}.length"), *length)?;
    }
    Ok(())
}
