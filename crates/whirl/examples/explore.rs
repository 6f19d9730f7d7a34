use whirl::dynamics::{Excitation, Scheme, Simulation};
use whirl::film::{self, Cavitation};
use whirl::statics::EquilibriumSolver;
use whirl::{stability, units, Case, JournalState};
fn main() {
    let mut case = Case::rk2000();
    case.speeds = units::parse_list("500:8000:500 rpm", units::Quantity::Speed).unwrap();
    for cav in [Cavitation::Sommerfeld, Cavitation::Reynolds] {
        case.film.cavitation = cav;
        let r = stability::sweep(&case).unwrap();
        println!(
            "{cav:?}: {:?} threshold {:?}",
            r.verdict,
            r.threshold
                .map(|(w, q)| (w * 60.0 / std::f64::consts::TAU, q))
        );
        for p in r.points.iter().step_by(3) {
            println!(
                "  {:.0} rpm: max re {:.3} whirl {:.4} logdec {:.3} ev {:?}",
                p.omega * 60.0 / std::f64::consts::TAU,
                p.max_real,
                p.whirl_ratio,
                p.log_decrement,
                p.eigenvalues
            );
        }
    }
    for cav in [Cavitation::Sommerfeld, Cavitation::Reynolds] {
        for scheme in [Scheme::TrBdf2, Scheme::Dopri5] {
            for rpm in [1000.0, 3000.0] {
                let omega = rpm * std::f64::consts::TAU / 60.0;
                let mut f = film::build(
                    case.film.kind,
                    cav,
                    &case.bearing,
                    &case.lubricant,
                    case.film.grid,
                )
                .unwrap();
                let eq = EquilibriumSolver::default()
                    .solve(
                        f.as_mut(),
                        &case.bearing,
                        &case.lubricant,
                        case.rotor.load_vector(),
                        omega,
                    )
                    .unwrap();
                for (name, exc, start) in [
                    ("free", Excitation::None, JournalState::at(0.0, 0.0)),
                    ("paper", Excitation::paper(9.6), eq.state()),
                ] {
                    let t = std::time::Instant::now();
                    let sim = Simulation {
                        scheme,
                        ..Default::default()
                    };
                    let run = sim.run(
                        f.as_mut(),
                        case.rotor.mass,
                        case.rotor.load_vector(),
                        &exc,
                        omega,
                        start,
                        |_| {},
                    );
                    match run {
                        Ok(run) => {
                            let last = run.orbit.samples.last().unwrap();
                            let emax = run
                                .orbit
                                .samples
                                .iter()
                                .skip(500)
                                .map(|s| s.eccentricity)
                                .fold(0.0, f64::max);
                            let emin = run
                                .orbit
                                .samples
                                .iter()
                                .skip(500)
                                .map(|s| s.eccentricity)
                                .fold(1.0, f64::min);
                            println!("{cav:?} {scheme:?} {rpm} {name}: {:?} steps {} rej {} solves {} jac {} in {:?}; last eps {:.4} range {:.4}..{:.4}", run.outcome, run.stats.steps, run.stats.rejected, run.stats.film_solves, run.stats.jacobians, t.elapsed(), last.eccentricity, emin, emax);
                        }
                        Err(e) => println!("{cav:?} {scheme:?} {rpm} {name}: error {e}"),
                    }
                }
            }
        }
    }
}
