//! The linear two-DoF model that the QP writers' unit tests share:
//! `[x, θ]` with `f_x = ẍ − g θ`, `f_z = g`, `ω_y = θ̇`, its limits, and
//! the settings, grid, envelope and objective of a QP on it.

use crate::chain::Limits;
use crate::grid::TimeGrid;
use crate::objective::Objective;
use crate::safety::Envelope;
use crate::settings::Settings;
use crate::state::State;

/// Gravity, m/s².
pub const G: f64 = 9.81;
/// The Jacobian's pattern: rows of `y`, columns of `(q, q̇, q̈)`.
pub const ROWS: [usize; 3] = [0, 0, 4];
pub const COLS: [usize; 3] = [4, 1, 3];
/// Its values.
pub const JAC: [f64; 3] = [1.0, -G, 1.0];
/// The outputs at rest.
pub const Y0: [f64; 6] = [0.0, 0.0, G, 0.0, 0.0, 0.0];

/// The default settings with `horizon` steps (the default grid), and the
/// grid, envelope and objective of the model under them.
pub fn setup(horizon: usize) -> (Settings, TimeGrid, Envelope, Objective) {
    let limits = Limits {
        q_min: vec![-0.3, -0.35],
        q_max: vec![0.3, 0.35],
        qd_min: vec![-0.5, -0.5],
        qd_max: vec![0.5, 0.5],
        qdd_min: vec![-5.0, -3.0],
        qdd_max: vec![5.0, 3.0],
    };
    let settings = Settings::builder().horizon(horizon).build().unwrap();
    let grid = TimeGrid::new(settings.blocks(), settings.dt());
    let envelope = Envelope::new(&limits, &["x", "theta"], settings.dt()).unwrap();
    let objective = Objective::new(&settings, &envelope);
    (settings, grid, envelope, objective)
}

/// A start moving toward a strong sustained reference: the state, the last
/// input and tracking error, and the references of `stages` stages.
pub struct MovingStart {
    pub x0: State,
    pub u_prev: [f64; 2],
    pub e_prev: [f64; 6],
    pub refs: Vec<[f64; 6]>,
}

/// The [`MovingStart`] of the solution tests.
pub fn moving_start(stages: usize) -> MovingStart {
    MovingStart {
        x0: State::new(&[0.1, -0.05], &[0.3, 0.1]).unwrap(),
        u_prev: [1.0, -0.5],
        e_prev: [0.3, 0.0, 0.0, 0.0, -0.02, 0.0],
        refs: (0..stages)
            .map(|k| {
                [
                    0.5 + 0.25 * k as f64,
                    0.0,
                    G,
                    0.0,
                    0.2 - 0.03 * k as f64,
                    0.0,
                ]
            })
            .collect(),
    }
}
