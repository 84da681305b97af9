//! [`DynamicState`]: what changes as a [`Simulation`] steps, taken out and given back
//! ([`Simulation::dynamic_state`], [`Simulation::set_dynamic_state`]), for the FMU's states.

use super::{ModelError, Simulation};
use crate::model::coupling::DynState;
use crate::model::params::check_speed;
use crate::model::sensors::Outputs;
#[cfg(doc)]
use crate::model::Params;

/// What changes as a [`Simulation`] steps: time origin and steps since it, position, speed,
/// the vehicle's and the beam's displacements, velocities and accelerations, the noise
/// streams' positions and the current sample. Everything else is derived from the
/// [`Params`] and rebuilt by [`Simulation::new`], so a simulation built from the same
/// parameters continues bit-identically from a state it is given
/// ([`Simulation::set_dynamic_state`]). Plain data: the FMU writes it into its FMU states.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicState {
    pub t_origin: f64,
    pub steps_since_origin: u64,
    pub x_front: f64,
    pub speed: f64,
    /// False while the beam is exactly at rest and unloaded.
    pub beam_active: bool,
    /// Vehicle displacements, velocities, accelerations (4 DOFs each).
    pub vehicle: [[f64; 4]; 3],
    /// Beam displacements, velocities, accelerations ([`Simulation::beam_dofs`] each).
    pub beam: [Vec<f64>; 3],
    /// Per noise channel ([`Simulation::noise_channels`]): ChaCha stream and word position.
    pub noise: Vec<(u64, u128)>,
    /// The current sample (`n_sensors` is the simulation's own).
    pub outputs: Outputs,
}

impl Simulation {
    /// Number of beam degrees of freedom (the length of each [`DynamicState::beam`] vector).
    pub fn beam_dofs(&self) -> usize {
        self.state.beam_u.len()
    }

    /// Number of noise streams (the length of [`DynamicState::noise`]).
    pub fn noise_channels(&self) -> usize {
        self.noise.rngs.len()
    }

    /// The dynamic state, to give back to a simulation of the same parameters.
    pub fn dynamic_state(&self) -> DynamicState {
        let st = &self.state;
        DynamicState {
            t_origin: self.t_origin,
            steps_since_origin: self.steps_since_origin,
            x_front: self.x_front,
            speed: self.speed,
            beam_active: st.beam_active,
            vehicle: [st.vehicle_u, st.vehicle_v, st.vehicle_a],
            beam: [st.beam_u.clone(), st.beam_v.clone(), st.beam_a.clone()],
            noise: self
                .noise
                .rngs
                .iter()
                .map(|r| (r.get_stream(), r.get_word_pos()))
                .collect(),
            outputs: self.outputs,
        }
    }

    /// Continues from `s` (taken from a simulation with the same parameters). Checked: the
    /// beam vectors' and noise streams' lengths, every value finite, the speed in range;
    /// an error (`ModelError::State`) leaves `self` unchanged.
    pub fn set_dynamic_state(&mut self, s: DynamicState) -> Result<(), ModelError> {
        let bad = |m: String| Err(ModelError::State(m));
        let n = self.beam_dofs();
        if let Some(v) = s.beam.iter().find(|v| v.len() != n) {
            return bad(format!("state has {} beam DOFs, expected {n}", v.len()));
        }
        if s.noise.len() != self.noise_channels() {
            return bad(format!(
                "state has {} noise streams, expected {}",
                s.noise.len(),
                self.noise_channels()
            ));
        }
        let o = &s.outputs;
        let finite = [s.t_origin, s.x_front, s.speed]
            .iter()
            .chain(s.vehicle.iter().flatten())
            .chain(s.beam.iter().flatten())
            .chain([o.t, o.x_front, o.bounce, o.pitch, o.w_mid, o.pitch_measured].iter())
            .chain(
                o.axle
                    .iter()
                    .chain(&o.force)
                    .chain(&o.h)
                    .chain(&o.road)
                    .chain(&o.bridge),
            )
            .all(|v| v.is_finite());
        if !finite {
            return bad("non-finite value in the state".into());
        }
        check_speed("vehicle_speed", s.speed).map_err(|e| ModelError::State(e.to_string()))?;
        let [vehicle_u, vehicle_v, vehicle_a] = s.vehicle;
        let [beam_u, beam_v, beam_a] = s.beam;
        self.state = DynState {
            vehicle_u,
            vehicle_v,
            vehicle_a,
            beam_u,
            beam_v,
            beam_a,
            beam_active: s.beam_active,
        };
        for (rng, (stream, word_pos)) in self.noise.rngs.iter_mut().zip(s.noise) {
            rng.set_stream(stream);
            rng.set_word_pos(word_pos);
        }
        self.t_origin = s.t_origin;
        self.steps_since_origin = s.steps_since_origin;
        self.x_front = s.x_front;
        self.speed = s.speed;
        self.outputs = Outputs {
            n_sensors: self.params.sensors.count(),
            ..s.outputs
        };
        Ok(())
    }
}
