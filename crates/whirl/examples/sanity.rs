use whirl::film::{self, Cavitation, FilmKind, Grid};
use whirl::statics::EquilibriumSolver;
use whirl::{Bearing, Lubricant};
fn main() {
    let b = Bearing { radius: 0.0127, length: 0.0254, clearance: 6.5 * 2.54e-5 };
    let l = Lubricant { viscosity: 0.025, density: 870.0 };
    for kind in FilmKind::ALL {
        for cav in Cavitation::ALL {
            let Ok(mut f) = film::build(kind, cav, &b, &l, Grid::PAPER) else { continue };
            let t = std::time::Instant::now();
            let p = EquilibriumSolver::default().solve(f.as_mut(), &b, &l, [0.0, -9.6], 1000.0 * std::f64::consts::TAU / 60.0);
            match p {
                Ok(p) => println!("{:9} {:10} eps {:.4} att {:.2} S {:.4} it {} res {:.2e} solves {} pmax {:.0} {:?}", kind.name(), cav.name(), p.eccentricity_ratio, p.attitude_angle.to_degrees(), p.sommerfeld_number, p.iterations, p.residual, f.solves(), p.max_pressure, t.elapsed()),
                Err(e) => println!("{:?} {:?} {e}", kind, cav),
            }
        }
    }
}
