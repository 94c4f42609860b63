//! Motion profiles: normalised time τ ∈ [0, 1] to the fraction s(τ) of the travel, with its
//! first two derivatives, and their names on the command line.

use std::f64::consts::PI;

/// A motion profile s(τ) with s(0) = 0, s(1) = 1.
///
/// | name         | s(τ)                                   | ṡ at the ends | s̈ at the ends |
/// |--------------|----------------------------------------|---------------|---------------|
/// | `constant`   | τ                                      | 1 (jumps)     | 0 (impulse)   |
/// | `trapezoid`  | ramp ⅓, cruise ⅓, ramp ⅓ (velocity)    | 0             | ±9/2 (jumps)  |
/// | `triangular` | ramp ½, ramp ½ (velocity)              | 0             | ±4 (jumps)    |
/// | `cycloidal`  | τ − sin(2πτ)/2π                        | 0             | 0             |
/// | `quintic`    | 10τ³ − 15τ⁴ + 6τ⁵                      | 0             | 0             |
///
/// (derivatives with respect to τ; with respect to time divide by T and T².)
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Profile {
    /// Constant velocity: s = τ, ds/dτ = 1 (ṡ = 1/T), d²s/dτ² = 0 everywhere on [0, 1].
    ///
    /// The mechanism starts and stops with a velocity jump from and to rest — an impulsive
    /// (Dirac) acceleration at τ = 0 and τ = 1 that no finite sample can hold. The samples at
    /// the ends report the cruise values ds/dτ = 1, d²s/dτ² = 0, i.e. the motion is taken as
    /// already moving at t = 0 and still moving at t = T.
    Constant,
    /// Trapezoidal velocity with equal thirds: constant acceleration 9/2 on τ ∈ [0, ⅓), cruise
    /// at ds/dτ = 3/2 on [⅓, ⅔), constant deceleration −9/2 on [⅔, 1].
    ///
    /// Why thirds: a ramp fraction r gives peak velocity 1/(1 − r) and acceleration
    /// 1/(r(1 − r)); shorter ramps lower the peak velocity but raise the acceleration without
    /// bound, r = ½ (the triangle) minimises the acceleration at twice the mean velocity.
    /// r = ⅓ is the usual compromise — as long cruising as ramping, peak velocity 1.5× the mean,
    /// acceleration only 12.5 % above the triangle's. The acceleration jumps at τ = 0, ⅓, ⅔, 1;
    /// at a corner (within [`CORNER`], so that every sample τ = k/N on one is treated alike)
    /// the value of the phase that begins there is returned (the deceleration at τ = 1). Other
    /// ramp fractions: [`trapezoidal`].
    Trapezoid,
    /// Cycloidal: s = τ − sin(2πτ)/2π. Zero velocity and acceleration at both ends, finite
    /// jerk jumps there.
    Cycloidal,
    /// Quintic polynomial 10τ³ − 15τ⁴ + 6τ⁵ (the default): zero velocity and acceleration at
    /// both ends, the lowest-degree polynomial with that property.
    #[default]
    Quintic,
    /// Triangular velocity (bang-bang acceleration): acceleration 4 on [0, ½), −4 on [½, 1];
    /// peak ds/dτ = 2 at τ = ½ (where the deceleration is returned). The trapezoid with no
    /// cruise ([`trapezoidal`] with ½).
    Triangular,
}

/// The value of a profile and its first two derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileValue {
    /// Fraction of the travel, s ∈ [0, 1].
    pub s: f64,
    /// Its first derivative.
    pub ds: f64,
    /// Its second derivative.
    pub dds: f64,
}

impl ProfileValue {
    /// Time derivatives over a duration `T`: (s, ds/dτ / T, d²s/dτ² / T²).
    pub fn over(self, duration: f64) -> ProfileValue {
        ProfileValue {
            s: self.s,
            ds: self.ds / duration,
            dds: self.dds / (duration * duration),
        }
    }
}

impl Profile {
    /// Every profile, in the order of the table above.
    pub const ALL: [Profile; 5] = [
        Profile::Constant,
        Profile::Trapezoid,
        Profile::Triangular,
        Profile::Cycloidal,
        Profile::Quintic,
    ];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Profile::Constant => "constant",
            Profile::Trapezoid => "trapezoid",
            Profile::Triangular => "triangular",
            Profile::Cycloidal => "cycloidal",
            Profile::Quintic => "quintic",
        }
    }

    /// (s, ds/dτ, d²s/dτ²) at normalised time τ, clamped to [0, 1].
    pub fn eval(self, tau: f64) -> ProfileValue {
        let t = tau.clamp(0.0, 1.0);
        match self {
            Profile::Constant => ProfileValue {
                s: t,
                ds: 1.0,
                dds: 0.0,
            },
            Profile::Trapezoid => trapezoidal(t, 1.0 / 3.0),
            Profile::Triangular => trapezoidal(t, 0.5),
            Profile::Cycloidal => {
                let w = 2.0 * PI;
                let s = if t == 1.0 { 1.0 } else { t - (w * t).sin() / w };
                ProfileValue {
                    s,
                    ds: 1.0 - (w * t).cos(),
                    dds: w * (w * t).sin(),
                }
            }
            Profile::Quintic => {
                let (t2, t3) = (t * t, t * t * t);
                ProfileValue {
                    s: t3 * (10.0 - 15.0 * t + 6.0 * t2),
                    ds: 30.0 * t2 * (1.0 - 2.0 * t + t2),
                    dds: 60.0 * t * (1.0 - 3.0 * t + 2.0 * t2),
                }
            }
        }
    }

    /// (s, ṡ, s̈) at time `t` of a motion lasting `duration` (time derivatives).
    pub fn at(self, t: f64, duration: f64) -> ProfileValue {
        self.eval(t / duration).over(duration)
    }
}

/// Distance in τ within which a sample counts as sitting on a corner of a piecewise profile.
pub const CORNER: f64 = 1e-12;

/// A trapezoidal velocity profile whose acceleration and deceleration ramps each last the
/// fraction `ramp` of the motion (0 < ramp ≤ ½; ½ is the triangular profile). Peak
/// ds/dτ = 1/(1 − ramp), acceleration ±1/(ramp·(1 − ramp)). τ is clamped to [0, 1]; a `ramp`
/// outside (0, ½] is clamped into it.
pub fn trapezoidal(tau: f64, ramp: f64) -> ProfileValue {
    let t = tau.clamp(0.0, 1.0);
    let r = ramp.clamp(f64::MIN_POSITIVE, 0.5);
    let v = 1.0 / (1.0 - r);
    let a = v / r;
    // A τ within CORNER of a corner is at it (k/N rounds either side of ⅓, ⅔), and the phase
    // that begins there applies.
    if t < r - CORNER {
        ProfileValue {
            s: 0.5 * a * t * t,
            ds: a * t,
            dds: a,
        }
    } else if t < 1.0 - r - CORNER {
        ProfileValue {
            s: 0.5 * a * r * r + v * (t - r),
            ds: v,
            dds: 0.0,
        }
    } else {
        let u = 1.0 - t;
        ProfileValue {
            s: 1.0 - 0.5 * a * u * u,
            ds: a * u,
            dds: -a,
        }
    }
}

impl std::fmt::Display for Profile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A profile name that is not one of [`Profile::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown motion profile `{given}`: expected one of {}",
    profile_names()
)]
pub struct UnknownProfile {
    /// The name as given.
    pub given: String,
}

/// The profile names, comma-separated, for help texts.
pub fn profile_names() -> String {
    Profile::ALL
        .iter()
        .map(|p| p.name())
        .collect::<Vec<_>>()
        .join(", ")
}

impl std::str::FromStr for Profile {
    type Err = UnknownProfile;

    /// A name of [`Profile::ALL`], ignoring case and surrounding space.
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let t = text.trim();
        Profile::ALL
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(t))
            .ok_or_else(|| UnknownProfile {
                given: text.to_string(),
            })
    }
}
