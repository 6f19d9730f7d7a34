//! `whirl study`: the paper's case study. This first version sweeps the statics and linear
//! coefficients over the paper's speeds for the 2π film and the cavitating film and writes
//! them as JSON and CSV; orbits, identification and the report follow.

use crate::case_args::{rpm, CaseArgs};
use anyhow::{Context, Result};
use std::io::Write;
use whirl::sweep;
use whirl::{Cavitation, Grid};

#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Speeds to sweep (default 500:8000:500 rpm).
    #[arg(long, value_name = "SPEEDS", default_value = "500:8000:500 rpm")]
    pub speeds: String,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "whirl-study")]
    pub out: std::path::PathBuf,
    /// A coarse, fast run (60x10 grid, every 1000 rpm).
    #[arg(long)]
    pub quick: bool,
}

pub fn run(args: &Args) -> Result<()> {
    let started = std::time::Instant::now();
    let mut base = args.case.case()?;
    let speeds = if args.quick {
        "1000:8000:1000 rpm"
    } else {
        args.speeds.as_str()
    };
    base.speeds =
        whirl::units::parse_list(speeds, whirl::units::Quantity::Speed).context("--speeds")?;
    if args.quick {
        base.film.grid = Grid {
            around: 60,
            along: 10,
        };
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let mut films = serde_json::Map::new();
    for cav in [Cavitation::Sommerfeld, Cavitation::Reynolds] {
        let mut case = base.clone();
        case.film.cavitation = cav;
        let reports = sweep::equilibria(&case, true)
            .into_iter()
            .zip(&case.speeds)
            .map(|(r, w)| r.with_context(|| format!("{} film at {:.0} rpm", cav.name(), rpm(*w))))
            .collect::<Result<Vec<_>>>()?;
        let path = args.out.join(format!("coefficients_{}.csv", cav.name()));
        let mut f = std::io::BufWriter::new(std::fs::File::create(&path)?);
        writeln!(
            f,
            "speed_rpm,sommerfeld,eccentricity,attitude_deg,Kxx,Kxy,Kyx,Kyy,Cxx,Cxy,Cyx,Cyy"
        )?;
        for r in &reports {
            let nd = r.coefficients_nd.as_ref().expect("asked for");
            let p = &r.point;
            let cells: Vec<String> = nd
                .stiffness
                .iter()
                .chain(nd.damping.iter())
                .flatten()
                .map(|v| v.to_string())
                .collect();
            writeln!(
                f,
                "{},{},{},{},{}",
                rpm(p.omega),
                p.sommerfeld_number,
                p.eccentricity_ratio,
                p.attitude_angle.to_degrees(),
                cells.join(",")
            )?;
        }
        f.flush()?;
        let items: Vec<_> = reports
            .iter()
            .map(|r| super::equilibrium::report_json(&case, r))
            .collect();
        films.insert(cav.name().to_string(), serde_json::Value::Array(items));
    }
    let summary = serde_json::json!({
        "case": base.name,
        "grid": base.film.grid.to_string(),
        "films": films,
        "elapsed_s": started.elapsed().as_secs_f64(),
    });
    std::fs::write(
        args.out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?,
    )?;
    eprintln!(
        "whirl study: wrote {} in {:.2} s",
        args.out.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
