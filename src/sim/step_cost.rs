//! The cost of the physics step (`mantra bench sim`): the settings it is measured at, one
//! simulation setting changed at a time from the defaults, and the measurement itself.

use std::time::Instant;

use super::{Actuation, SimConfig, SimError, World};

/// The settings `mantra bench sim` measures, each with its label: the default (kinematic)
/// and motors actuation; with `levers`, for each actuation mode every lever of
/// [`SimConfig`] changed alone from the defaults (fixed links not merged, only the wheels
/// frozen, 2 and 4 solver iterations, 1 and 8 PGS iterations, no stabilization pass,
/// friction only in the stabilization pass, a 4 ms physics step), all from `base` (the
/// robot's configuration, [`SimConfig::for_robot`]).
pub fn step_cost_settings(base: &SimConfig, levers: bool) -> Vec<(String, SimConfig)> {
    let base = base.clone();
    let mut settings = vec![
        ("kinematic (default)".to_string(), base.clone()),
        (
            "motors".to_string(),
            SimConfig {
                actuation: Actuation::Motors,
                ..base.clone()
            },
        ),
    ];
    if !levers {
        return settings;
    }
    for actuation in [Actuation::Kinematic, Actuation::Motors] {
        let name = format!("{actuation:?}").to_lowercase();
        let with = |config: SimConfig| SimConfig {
            actuation,
            ..config
        };
        settings.push((
            format!("{name}, fixed links not merged"),
            with(SimConfig {
                merge_fixed_links: false,
                ..base.clone()
            }),
        ));
        settings.push((
            format!("{name}, only the wheels frozen"),
            with(SimConfig {
                frozen_joints: Vec::new(),
                ..base.clone()
            }),
        ));
        for iterations in [2, 4] {
            settings.push((
                format!("{name}, {iterations} solver iterations"),
                with(SimConfig {
                    solver_iterations: iterations,
                    ..base.clone()
                }),
            ));
        }
        for sweeps in [1, 8] {
            settings.push((
                format!("{name}, {sweeps} PGS iteration(s)"),
                with(SimConfig {
                    pgs_iterations: sweeps,
                    ..base.clone()
                }),
            ));
        }
        settings.push((
            format!("{name}, no stabilization pass"),
            with(SimConfig {
                stabilization_iterations: 0,
                ..base.clone()
            }),
        ));
        settings.push((
            format!("{name}, friction not in bias pass"),
            with(SimConfig {
                friction_in_bias_pass: false,
                ..base.clone()
            }),
        ));
        settings.push((
            format!("{name}, 4 ms physics step"),
            with(SimConfig {
                physics_step: 0.004,
                control_period: 0.012,
                ..base.clone()
            }),
        ));
    }
    settings
}

/// The measured cost of the physics step of one world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepCost {
    /// Rigid bodies of the robot's multibody.
    pub bodies: usize,
    /// Degrees of freedom of the robot's multibody.
    pub dofs: usize,
    /// Wall time of one physics step, s (the fastest of the measurements).
    pub step_s: f64,
    /// Physics step over its wall time.
    pub real_time_factor: f64,
}

/// Steps `world` under its current command for `seconds` of simulated time (whole control
/// periods, at least one) `repeat` times in a row, and returns the cost of one physics step
/// from the fastest stretch, so that other work on a shared machine inflates it less.
pub fn measure_step_cost(
    world: &mut World,
    seconds: f64,
    repeat: usize,
) -> Result<StepCost, SimError> {
    let periods = (seconds / world.config().control_period).round().max(1.0) as usize;
    let steps = (periods * world.config().substeps()) as f64;
    let mut fastest = f64::INFINITY;
    for _ in 0..repeat.max(1) {
        let start = Instant::now();
        for _ in 0..periods {
            world.step()?;
        }
        fastest = fastest.min(start.elapsed().as_secs_f64());
    }
    let step_s = fastest / steps;
    Ok(StepCost {
        bodies: world.robot_body_count(),
        dofs: world.robot_dof_count(),
        step_s,
        real_time_factor: world.config().physics_step / step_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_lever_setting_differs_from_the_default_of_its_mode_in_one_setting() {
        let base = SimConfig {
            frozen_joints: vec!["neck".to_string()],
            ..SimConfig::default()
        };
        assert_eq!(step_cost_settings(&base, false).len(), 2);
        let settings = step_cost_settings(&base, true);
        assert_eq!(settings.len(), 2 + 2 * 9);
        let labels: Vec<&str> = settings.iter().map(|(l, _)| l.as_str()).collect();
        let unique: std::collections::BTreeSet<&str> = labels.iter().copied().collect();
        assert_eq!(unique.len(), labels.len(), "{labels:?}");
        for (label, config) in &settings[2..] {
            let mode = if label.starts_with("motors") {
                Actuation::Motors
            } else {
                Actuation::Kinematic
            };
            assert_eq!(config.actuation, mode, "{label}");
            let default = SimConfig {
                actuation: mode,
                ..base.clone()
            };
            let differs = [
                config.merge_fixed_links != default.merge_fixed_links,
                config.frozen_joints != default.frozen_joints,
                config.solver_iterations != default.solver_iterations,
                config.pgs_iterations != default.pgs_iterations,
                config.stabilization_iterations != default.stabilization_iterations,
                config.friction_in_bias_pass != default.friction_in_bias_pass,
                config.physics_step != default.physics_step,
            ];
            assert_eq!(differs.iter().filter(|d| **d).count(), 1, "{label}");
            // A physics step must divide the control period.
            let substeps = config.control_period / config.physics_step;
            assert!((substeps - substeps.round()).abs() < 1e-9, "{label}");
        }
    }
}
