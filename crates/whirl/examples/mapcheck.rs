use whirl::film::map::{FilmMap, MapResolution};
use whirl::film::{self, Cavitation, FilmKind, Grid};
use whirl::{Case, FilmModel, JournalState};
fn main() {
    let case = Case::rk2000();
    let c = case.bearing.clearance;
    let omega = 300.0;
    for cav in Cavitation::ALL {
        for res in [MapResolution { eccentricity_nodes: 64, direction_nodes: 64, top: 0.985 }, MapResolution::default(), MapResolution { eccentricity_nodes: 192, direction_nodes: 192, top: 0.985 }] {
            let t = std::time::Instant::now();
            let mk = || film::build(FilmKind::Reynolds, cav, &case.bearing, &case.lubricant, Grid::PAPER);
            let mut m = FilmMap::build(&mk, cav, res).unwrap();
            let built = t.elapsed();
            let mut seed = 12345u64;
            let mut rnd = || { seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407); (seed >> 11) as f64 / (1u64 << 53) as f64 };
            let states: Vec<JournalState> = (0..400).map(|_| {
                let e = 0.9 * rnd().sqrt(); let p = if std::env::var("PSI0").is_ok() { 0.0 } else { std::f64::consts::TAU * rnd() };
                JournalState { x: e * c * p.cos(), y: e * c * p.sin(), vx: (rnd() - 0.5) * c * omega, vy: (rnd() - 0.5) * c * omega }
            }).collect();
            let err = m.max_relative_error(&states, omega).unwrap();
            let t2 = std::time::Instant::now();
            for s in &states { let _ = m.force(s, omega).unwrap(); }
            println!("{cav:?} {:?}: built in {built:?}, max rel err {err:.2e}, eval {:?}/force", (res.eccentricity_nodes, res.direction_nodes), t2.elapsed() / 400);
        }
    }
}
