//! The drive forces along a reference study's sweep: at every sample, the generalised force
//! each input needs when the swept input moves at a constant unit rate (1 rad/s or 1 m/s) and
//! the others are held, with the file's gravity — the weight the drive lifts plus the velocity
//! terms at that speed — and the power, kinetic and potential energy. Computed by the inverse
//! dynamics ([`crate::dynamics::InverseDynamics`]) on the sweep's own configurations; rendered
//! by the generic report when the mechanism has mass properties.

use crate::dynamics::{InverseDynamics, MassModel};
use crate::input_sweep::{Sweep, is_translation};
use crate::solve::Kinematics;
use screwkit_graph::{Mechanism, Topology};

/// One sample: the swept input's value and what the drives need there.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveSample {
    /// The swept input's value (displacement from the reference; rad or m).
    pub input: f64,
    /// Each input's generalised force, in the order of [`DriveSweep::inputs`] (N·m or N).
    pub tau: Vec<f64>,
    /// Σ τ q̇ (W): the swept input's τ times its unit rate.
    pub power: f64,
    /// Kinetic energy at the unit rate (J).
    pub kinetic: f64,
    /// Potential energy in the file's gravity (J).
    pub potential: f64,
}

/// The drive forces at the sweep's samples.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveSweep {
    /// The inputs' labels, in the order of each sample's `tau`.
    pub inputs: Vec<String>,
    /// Whether each input is a translation (its force in N) rather than a rotation (N·m).
    pub linear: Vec<bool>,
    /// One per sweep sample, in the sweep's order.
    pub samples: Vec<DriveSample>,
}

impl DriveSweep {
    /// The drive forces of `m` with the mass properties `mass` along `sweep` (the sweep of
    /// [`crate::ReferenceStudy`]). An error is a sentence for the report (the motion or the
    /// mass properties that could not be evaluated, and where).
    pub fn compute(m: &Mechanism, sweep: &Sweep, mass: MassModel<f64>) -> Result<Self, String> {
        let topology = Topology::new(m);
        let k = Kinematics::new(m, &topology).map_err(|e| e.to_string())?;
        let dynamics = InverseDynamics::with_mass(m, mass).map_err(|e| e.to_string())?;
        let rates: Vec<f64> = (k.inputs.iter())
            .map(|&f| if f == sweep.freedom { 1.0 } else { 0.0 })
            .collect();
        let accels = vec![0.0; k.inputs.len()];
        let samples = (sweep.samples.iter())
            .map(|x| {
                let at = |e: String| format!("at {} = {:+.6}: {e}", sweep.label, x.input);
                let state = (k.motion(&x.q, &rates, &accels)).map_err(|e| at(e.to_string()))?;
                let d = dynamics.at(&k, &state).map_err(|e| at(e.to_string()))?;
                Ok(DriveSample {
                    input: x.input,
                    tau: d.tau,
                    power: d.power,
                    kinetic: d.kinetic,
                    potential: d.potential,
                })
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(Self {
            inputs: (k.inputs.iter())
                .map(|&f| k.model.freedoms[f].label.clone())
                .collect(),
            linear: (k.inputs.iter())
                .map(|&f| is_translation(m, &k, f))
                .collect(),
            samples,
        })
    }
}
