//! External dynamic forces on the journal.
//!
//! A sum of sinusoids per direction, a rotating unbalance, or nothing.
//!
//! ## The `paper` preset
//!
//! The paper excites the journal with "two independent sinusoidal forces" in x and y of
//! amplitude W/2 each, without giving their frequencies. Identification of all the
//! coefficients needs a rich, well-conditioned design: the x and y forces must not be
//! coherent (else Δx and Δy move in a fixed ratio and the x- and y-columns of the regression
//! are collinear), displacement and velocity must not stay in quadrature at a single
//! frequency per direction for the nonlinear terms, and no force may sit on the synchronous
//! 1× line or the 0.48× oil-whirl line, which free motion fills by itself. whirl's default:
//! x at 0.31× and y at 0.73× running speed — incommensurate with each other and with 1× and
//! 0.5×, so that over the 64 revolutions of a τ = 400 record the pair (Δx, Δy) sweeps the
//! whole plane of the orbit and the products of the nonlinear basis stay independent.

/// Frequency of a sinusoid: absolute, or a multiple of the running speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Frequency {
    /// rad/s.
    Absolute(f64),
    /// Multiple of the spin speed ω.
    Order(f64),
}

impl Frequency {
    /// rad/s at spin speed ω.
    pub fn at(self, omega: f64) -> f64 {
        match self {
            Frequency::Absolute(w) => w,
            Frequency::Order(k) => k * omega,
        }
    }
}

/// `A sin(Ω t + φ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sinusoid {
    /// Amplitude A, N.
    pub amplitude: f64,
    pub frequency: Frequency,
    /// Phase φ, rad.
    pub phase: f64,
}

/// An external dynamic force `F_ext(t)` on the journal.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Excitation {
    /// Free response.
    #[default]
    None,
    /// Independent sums of sinusoids in x and y.
    Sinusoids { x: Vec<Sinusoid>, y: Vec<Sinusoid> },
    /// A rotating unbalance `m_u e_u` (kg·m): `F = m_u e_u ω² (cos(ωt + φ), sin(ωt + φ))`,
    /// turning with the journal (+θ).
    Unbalance { mass_eccentricity: f64, phase: f64 },
}

/// The paper preset's frequencies as multiples of running speed (see the module docs).
pub const PAPER_ORDERS: [f64; 2] = [0.31, 0.73];

impl Excitation {
    /// The paper's excitation: W/2 in x at 0.31× and W/2 in y at 0.73× running speed.
    pub fn paper(load: f64) -> Excitation {
        let s = |k: f64| Sinusoid {
            amplitude: 0.5 * load,
            frequency: Frequency::Order(k),
            phase: 0.0,
        };
        Excitation::Sinusoids {
            x: vec![s(PAPER_ORDERS[0])],
            y: vec![s(PAPER_ORDERS[1])],
        }
    }

    /// The force at time t (s) for spin speed ω, N.
    pub fn force(&self, t: f64, omega: f64) -> [f64; 2] {
        match self {
            Excitation::None => [0.0, 0.0],
            Excitation::Sinusoids { x, y } => {
                let sum = |list: &[Sinusoid]| {
                    list.iter()
                        .map(|s| s.amplitude * (s.frequency.at(omega) * t + s.phase).sin())
                        .sum::<f64>()
                };
                [sum(x), sum(y)]
            }
            Excitation::Unbalance {
                mass_eccentricity,
                phase,
            } => {
                let a = mass_eccentricity * omega * omega;
                let arg = omega * t + phase;
                [a * arg.cos(), a * arg.sin()]
            }
        }
    }

    /// Every value finite (for validation).
    pub fn is_finite(&self) -> bool {
        match self {
            Excitation::None => true,
            Excitation::Sinusoids { x, y } => x.iter().chain(y).all(|s| {
                s.amplitude.is_finite() && s.phase.is_finite() && s.frequency.at(1.0).is_finite()
            }),
            Excitation::Unbalance {
                mass_eccentricity,
                phase,
            } => mass_eccentricity.is_finite() && phase.is_finite(),
        }
    }
}
