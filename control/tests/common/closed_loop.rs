//! Closed-loop simulation of a Controller on a RobotModel plant with RK4.

use control::{Controller, Inputs, Outputs};
use robot_model::{Pose, RobotModel};

use super::rk4_plant::{rk4_step, State};

/// How the controller is sampled by the simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sampling {
    /// The law is evaluated at every RK4 stage (continuous-time control law), step h.
    EveryStage { h: f64 },
    /// Zero-order hold: τ computed every `period`, held over `substeps` RK4 steps.
    ZeroOrderHold { period: f64, substeps: usize },
}

/// One recorded sample of the simulation (at the start of each step).
#[derive(Clone, Copy, Debug)]
pub struct Sample<const N: usize> {
    pub t: f64,
    pub state: State<N>,
    pub outputs: Outputs<N>,
}

/// Simulate `duration` seconds from `initial`; `inputs(t)` gives the controller inputs
/// apart from q and q̇. Panics (test failure) when the controller reports an error.
pub fn simulate<R: RobotModel<N>, const N: usize>(
    plant: &R,
    controller: &mut Controller<impl RobotModel<N>, N>,
    initial: State<N>,
    duration: f64,
    sampling: Sampling,
    inputs: impl Fn(f64) -> Inputs<N>,
) -> Vec<Sample<N>> {
    let mut samples = Vec::new();
    let mut state = initial;
    let mut t = 0.0;
    let (period, substeps) = match sampling {
        Sampling::EveryStage { h } => (h, 1),
        Sampling::ZeroOrderHold { period, substeps } => (period, substeps),
    };
    let steps = (duration / period).round() as usize;
    for step in 0..=steps {
        t = step as f64 * period;
        let mut input = inputs(t);
        input.q = state.q;
        input.dq = state.dq;
        let mut outputs = Outputs::default();
        if let Err(error) = controller.step(t, period, &input, &mut outputs) {
            panic!("controller error at t = {t}: {error}");
        }
        samples.push(Sample { t, state, outputs });
        if step == steps {
            break;
        }
        match sampling {
            Sampling::EveryStage { h } => {
                state = rk4_step(plant, t, h, &state, |ts, s| {
                    let mut input = inputs(ts);
                    input.q = s.q;
                    input.dq = s.dq;
                    let mut stage_outputs = Outputs::default();
                    if let Err(error) = controller.step(ts, h, &input, &mut stage_outputs) {
                        panic!("controller error at stage t = {ts}: {error}");
                    }
                    stage_outputs.tau
                });
            }
            Sampling::ZeroOrderHold { .. } => {
                let h = period / substeps as f64;
                for sub in 0..substeps {
                    let tau = outputs.tau;
                    state = rk4_step(plant, t + sub as f64 * h, h, &state, |_, _| tau);
                }
            }
        }
    }
    let _ = t;
    samples
}

/// Tip position of the plant at q.
pub fn tip_position<R: RobotModel<N>, const N: usize>(model: &R, q: &[f64; N]) -> [f64; 3] {
    let mut pose = Pose::default();
    model.forward_kinematics(q, &mut pose);
    pose.position
}
