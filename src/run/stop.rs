//! When a run stops: the conditions of the scenario's `[end]`, the solver's guards and an empty
//! domain, asked at the start and at each output time once that time's rows are written.

use std::fmt;

use crate::math::Real;
use crate::measure::FlowRecord;
use crate::output::summary::Status;
use crate::scenario::schema::EndCondition;
use crate::sph::params::DilationGuard;
use crate::sph::{GuardLimits, Solver, SolverError};

/// Why a run stopped. Its text is `summary.json`'s `stop_reason`.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum StopReason {
    /// No particle is left in the domain.
    Emptied,
    /// The simulated time reached `end.time` (s).
    EndTime(Real),
    /// A guard of the solver stopped the last interval: its diagnosis.
    Guard(String),
    /// The kinetic energy and the mass in the domain changed by less than the tolerance over
    /// the window (relative changes; window and time in s).
    Steady {
        window: Real,
        kinetic_energy_change: Real,
        mass_change: Real,
        tolerance: Real,
        time: Real,
    },
    /// Every particle was slower than `speed` (m/s) at `time` (s).
    Rest { speed: Real, time: Real },
    /// The run was asked to stop (its `RunOptions::interrupt` was set) and stopped after the
    /// step in progress, at `time` (s).
    Interrupted { time: Real },
    /// The dilation guard (`guards.dilation = "stop"`): at `time` (s) the share `fraction` of
    /// the interior's mass had a fill below `min_fill`, between chainages `from` and `to` (m),
    /// the interior's median fill `median`; `max` is `guards.max_dilated_fraction`.
    Dilated {
        time: Real,
        fraction: Real,
        min_fill: Real,
        max: Real,
        from: Real,
        to: Real,
        median: Real,
    },
}

impl StopReason {
    /// The status a run that stopped for this reason ends with.
    pub fn status(&self) -> Status {
        match self {
            Self::Guard(_) | Self::Dilated { .. } => Status::Failed,
            Self::Interrupted { .. } => Status::Interrupted,
            Self::Emptied | Self::EndTime(_) | Self::Steady { .. } | Self::Rest { .. } => {
                Status::Completed
            }
        }
    }
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Emptied => write!(f, "all material left the domain"),
            Self::EndTime(t_end) => write!(f, "end time {t_end} s reached"),
            Self::Guard(e) => write!(f, "stopped by a guard: {e}"),
            Self::Steady {
                window,
                kinetic_energy_change,
                mass_change,
                tolerance,
                time,
            } => write!(
                f,
                "steady state: over the last {window} s (end.steady_window) the kinetic energy changed by {:.3} % and the mass in the domain by {:.3} %, both below end.steady_tolerance = {} %, at t = {time} s",
                100.0 * kinetic_energy_change,
                100.0 * mass_change,
                100.0 * tolerance,
            ),
            Self::Rest { speed, time } => write!(
                f,
                "flow at rest: every particle slower than end.rest_speed = {speed} m/s at t = {time} s"
            ),
            Self::Interrupted { time } => write!(
                f,
                "interrupted at t = {time:.4} s: asked to stop, it stopped after the step in progress"
            ),
            Self::Dilated {
                time,
                fraction,
                min_fill,
                max,
                from,
                to,
                median,
            } => write!(
                f,
                "stopped by the dilation guard at t = {time} s: {:.1} % of the interior's mass, between s = {from:.4} m and s = {to:.4} m, has a fill below guards.min_fill = {min_fill} (the interior's median fill is {median:.3}), more than guards.max_dilated_fraction = {:.1} %: the material has opened up beyond a dense granular flow; numerics.tension = true keeps it dense",
                100.0 * fraction,
                100.0 * max
            ),
        }
    }
}

/// An output time reached after an interval of steps.
pub(super) struct Output<'a> {
    /// The records so far, this time's last.
    pub records: &'a [FlowRecord],
    /// The solver's diagnosis when a guard ended the interval early.
    pub failure: Option<&'a SolverError>,
}

/// The stop conditions of a run.
pub(super) struct Stop {
    end: EndCondition,
    /// `guards.min_fill` and `guards.max_dilated_fraction` when `guards.dilation = "stop"`.
    dilation: Option<(Real, Real)>,
}

impl Stop {
    /// The conditions of the scenario's `[end]` and its dilation guard.
    pub fn new(end: &EndCondition, guards: &GuardLimits) -> Self {
        Self {
            end: end.clone(),
            dilation: (guards.dilation == DilationGuard::Stop)
                .then_some((guards.min_fill, guards.max_dilated_fraction)),
        }
    }

    /// Why the run stops now, if it does. `output` is `None` at the start, which is never a
    /// guard's stop, steady or at rest; an output time is checked in the order guard, steady,
    /// rest, then empty domain and end time. `interrupted` (the run was asked to stop) comes
    /// last: a run asked to stop just as it met its own end says that end.
    pub fn check(
        &self,
        solver: &Solver,
        output: Option<Output>,
        interrupted: bool,
    ) -> Option<StopReason> {
        // While an inlet still feeds the scene (a hydrograph whose flow has not come yet), an
        // empty or resting domain is not the end.
        let feeding = solver.inflow().is_some_and(|f| f.active(solver.time()));
        if let Some(out) = output {
            if let Some(e) = out.failure {
                return Some(StopReason::Guard(e.to_string()));
            }
            if let (Some((min_fill, max)), Some(r)) = (self.dilation, out.records.last())
                && r.dilated_fraction > max
            {
                return Some(StopReason::Dilated {
                    time: r.time,
                    fraction: r.dilated_fraction,
                    min_fill,
                    max,
                    from: r.dilated_from_s,
                    to: r.dilated_to_s,
                    median: r.interior_fill,
                });
            }
            if let Some(last) = out.records.last() {
                let reason = self
                    .steady(last, out.records)
                    .or_else(|| self.rest(last).filter(|_| !feeding));
                if reason.is_some() {
                    return reason;
                }
            }
        }
        if solver.particles().is_empty() && !feeding {
            return Some(StopReason::Emptied);
        }
        let t_end = self.end.time;
        if solver.time() >= t_end * (1.0 - 1e-12) {
            return Some(StopReason::EndTime(t_end));
        }
        interrupted.then(|| StopReason::Interrupted {
            time: solver.time(),
        })
    }

    /// Steady: compared with the last record at least a window before `r`.
    fn steady(&self, r: &FlowRecord, records: &[FlowRecord]) -> Option<StopReason> {
        let w = self.end.steady_window?;
        if r.time < self.end.min_time || r.time < w {
            return None;
        }
        let before = records.iter().rev().find(|p| p.time <= r.time - w + 1e-9)?;
        let tol = self.end.steady_tolerance;
        let change = |a: Real, b: Real| (a - b).abs() / a.abs().max(b.abs()).max(1e-300);
        let (dke, dm) = (
            change(r.kinetic_energy, before.kinetic_energy),
            change(r.mass, before.mass),
        );
        (dke < tol && dm < tol && r.kinetic_energy > 0.0).then_some(StopReason::Steady {
            window: w,
            kinetic_energy_change: dke,
            mass_change: dm,
            tolerance: tol,
            time: r.time,
        })
    }

    /// At rest: every particle slower than `end.rest_speed` at `r`.
    fn rest(&self, r: &FlowRecord) -> Option<StopReason> {
        let v = self.end.rest_speed?;
        (r.time >= self.end.min_time && r.max_speed < v).then_some(StopReason::Rest {
            speed: v,
            time: r.time,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::StopReason;

    #[test]
    fn reasons_read_as_summary_json_says_them() {
        assert_eq!(StopReason::EndTime(4.0).to_string(), "end time 4 s reached");
        assert_eq!(
            StopReason::Rest {
                speed: 0.05,
                time: 2.5
            }
            .to_string(),
            "flow at rest: every particle slower than end.rest_speed = 0.05 m/s at t = 2.5 s"
        );
        assert_eq!(
            StopReason::Steady {
                window: 0.5,
                kinetic_energy_change: 0.001234,
                mass_change: 0.0,
                tolerance: 0.01,
                time: 3.0
            }
            .to_string(),
            "steady state: over the last 0.5 s (end.steady_window) the kinetic energy changed by 0.123 % and the mass in the domain by 0.000 %, both below end.steady_tolerance = 1 %, at t = 3 s"
        );
        assert_eq!(
            StopReason::Emptied.to_string(),
            "all material left the domain"
        );
        assert_eq!(
            StopReason::Interrupted { time: 1.25 }.to_string(),
            "interrupted at t = 1.2500 s: asked to stop, it stopped after the step in progress"
        );
    }

    #[test]
    fn each_reason_ends_with_its_status() {
        use crate::output::summary::Status;
        assert_eq!(StopReason::EndTime(4.0).status(), Status::Completed);
        assert_eq!(StopReason::Emptied.status(), Status::Completed);
        assert_eq!(StopReason::Guard("x".into()).status(), Status::Failed);
        assert_eq!(
            StopReason::Interrupted { time: 1.0 }.status(),
            Status::Interrupted
        );
    }
}
