//! `whirl identify ORBIT.csv` and `whirl taylor`.

use crate::case_args::{rpm, CaseArgs};
use crate::table::Table;
use anyhow::{Context, Result};
use serde_json::{json, Map, Value};
use whirl::identify::{Conditions, Derivatives, Identification, Identifier};
use whirl::monomial::{Basis, Expansion, Monomial};
use whirl::taylor;
use whirl::units::{self, Quantity};

#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// The record: a `whirl simulate` orbit, or any CSV with t,x,y,fx,fy (SI).
    pub orbit: std::path::PathBuf,
    #[command(flatten)]
    pub case: CaseArgs,
    /// Journal mass (default: the case's).
    #[arg(long)]
    pub mass: Option<String>,
    /// linear | paper | full
    #[arg(long, default_value = "paper")]
    pub basis: Basis,
    /// Order of the expansion, 1–3.
    #[arg(long, default_value_t = 3)]
    pub order: u32,
    /// Static position X,Y (m or with units); `estimate` fits a constant term; default: the
    /// case's equilibrium at the speed.
    #[arg(long)]
    pub static_position: Option<String>,
    /// Savitzky–Golay half-width when the record has no velocities/accelerations.
    #[arg(long, default_value_t = 3)]
    pub window: usize,
    /// Write the measured-versus-fitted force plot (SVG and PNG beside it).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<std::path::PathBuf>,
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args, Debug, Clone)]
pub struct TaylorArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    #[arg(long, default_value_t = 3)]
    pub order: u32,
    #[arg(long)]
    pub json: bool,
}

/// `{"fx": {...}, "fy": {...}}` maps of an expansion's displacement, velocity and mixed terms.
pub fn expansion_json(e: &dyn Expansion, values: Option<&[Vec<f64>; 2]>) -> (Value, Value, Value) {
    let values = values.unwrap_or(e.coefficients());
    let mut maps: [Map<String, Value>; 6] = Default::default();
    for (k, m) in e.terms().iter().enumerate() {
        let (d, v) = m.letters();
        for i in 0..2 {
            let val = json!(values[i][k]);
            if m.is_displacement() {
                maps[i].insert(d.clone(), val);
            } else if m.is_velocity() {
                maps[2 + i].insert(v.clone(), val);
            } else {
                maps[4 + i].insert(m.name(), val);
            }
        }
    }
    let [a, b, c, d, e2, f] = maps;
    (
        json!({"fx": a, "fy": b}),
        json!({"fx": c, "fy": d}),
        json!({"fx": e2, "fy": f}),
    )
}

fn identification_json(id: &Identification) -> Value {
    let (stiffness, damping, terms) = expansion_json(id, None);
    let (se_k, se_c, se_t) = expansion_json(id, Some(&id.std_error));
    let (variation_k, variation_c) = id.variation_along_orbit();
    let mut v = json!({
        "basis": id.basis.name(),
        "order": id.order,
        "K_nd": id.stiffness_nd(),
        "C_nd": id.damping_nd(),
        "stiffness": stiffness,
        "damping": damping,
        "std_error": {"stiffness": se_k, "damping": se_c, "terms": se_t},
        "r2": {"fx": id.r2[0], "fy": id.r2[1]},
        "nrmse": {"fx": id.nrmse[0], "fy": id.nrmse[1]},
        "holdout_nrmse": {"fx": id.holdout_nrmse[0], "fy": id.holdout_nrmse[1]},
        "condition_number": id.condition_number,
        "rank": id.rank,
        "columns": id.columns,
        "samples": id.samples,
        "constant": id.constant,
        "variation_along_orbit": {"K": variation_k, "C": variation_c},
        "derivatives": match &id.derivatives {
            Derivatives::Given => json!("given"),
            Derivatives::SavitzkyGolay { half_width, degree } => json!({"savitzky_golay": {"half_width": half_width, "degree": degree}}),
        },
        "warnings": id.warnings,
    });
    if id.basis == Basis::Full {
        v["terms"] = terms;
    }
    let paper: Map<String, Value> = id
        .paper_parameters()
        .into_iter()
        .map(|(k, x)| (k, json!(x)))
        .collect();
    v["paper_notation"] = json!({
        "convention": "a monomial shared by several of the paper's parameters is split equally between them (the minimum-norm solution of Eqs. 11-12)",
        "parameters": paper,
    });
    v
}

pub fn run(args: &Args) -> Result<()> {
    let case = args.case.case()?;
    let omega = case.speed();
    let file = std::fs::File::open(&args.orbit)
        .with_context(|| format!("cannot open {}", args.orbit.display()))?;
    let record = whirl::orbit_io::read_csv(std::io::BufReader::new(file))
        .with_context(|| format!("{}", args.orbit.display()))?;
    let mass = match &args.mass {
        Some(s) => units::parse(s, Quantity::Mass).with_context(|| format!("--mass `{s}`"))?,
        None => case.rotor.mass,
    };
    let static_position = match args.static_position.as_deref() {
        Some("estimate") => None,
        Some(text) => {
            let (a, b) = text
                .split_once(',')
                .context("--static-position: expected X,Y or estimate")?;
            Some([
                units::parse(a, Quantity::Length)?,
                units::parse(b, Quantity::Length)?,
            ])
        }
        None => {
            let (_, p) = whirl::sweep::equilibrium(&case, omega).with_context(|| {
                format!(
                    "static position from the case's equilibrium at {:.0} rpm",
                    rpm(omega)
                )
            })?;
            Some([p.x, p.y])
        }
    };
    let cond = Conditions {
        mass,
        clearance: case.bearing.clearance,
        omega,
        load: case.rotor.load,
        static_position,
    };
    let identifier = Identifier {
        basis: args.basis,
        order: args.order,
        savitzky_golay_half_width: args.window,
        ..Default::default()
    };
    let id = identifier.identify(&record, &cond)?;
    for w in &id.warnings {
        eprintln!("whirl: warning: {w}");
    }
    if let Some(path) = &args.plot {
        crate::figures::write_fit_figure(&id, path)?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&identification_json(&id))?
        );
        return Ok(());
    }
    println!(
        "{} basis, order {}: {} samples, {} unknowns per component, rank {}, condition number {:.3e}",
        id.basis.name(),
        id.order,
        id.samples,
        id.columns,
        id.rank,
        id.condition_number
    );
    let mut t = Table::new(&["term", "f_x / F₀", "± 95 %", "f_y / F₀", "± 95 %"]);
    for (k, m) in id.terms.iter().enumerate() {
        t.row(vec![
            m.name(),
            format!("{:.5}", id.coefficients[0][k]),
            format!("{:.2e}", id.interval95[0][k]),
            format!("{:.5}", id.coefficients[1][k]),
            format!("{:.2e}", id.interval95[1][k]),
        ]);
    }
    print!("{}", t.render());
    println!(
        "R²: {:.5} / {:.5}   NRMSE: {:.4} / {:.4}   hold-out NRMSE: {:.4} / {:.4}",
        id.r2[0], id.r2[1], id.nrmse[0], id.nrmse[1], id.holdout_nrmse[0], id.holdout_nrmse[1]
    );
    Ok(())
}

pub fn run_taylor(args: &TaylorArgs) -> Result<()> {
    let case = args.case.case()?;
    let omega = case.speed();
    let (mut f, p) = whirl::sweep::equilibrium(&case, omega)?;
    let t = taylor::taylor(
        f.as_mut(),
        &p.state(),
        omega,
        case.rotor.load,
        args.order,
        None,
    )?;
    if args.json {
        let (stiffness, damping, terms) = expansion_json(&t, None);
        let (ek, ec, et) = expansion_json(&t, Some(&t.error_estimate));
        let v = json!({
            "speed_rpm": rpm(omega),
            "order": t.order,
            "eccentricity": p.eccentricity_ratio,
            "K_nd": t.stiffness_nd(),
            "C_nd": t.damping_nd(),
            "stiffness": stiffness,
            "damping": damping,
            "terms": terms,
            "error_estimate": {"stiffness": ek, "damping": ec, "terms": et},
            "step": t.step,
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!("Taylor coefficients of the film force at the equilibrium (ε = {:.4}, {:.0} rpm), nondimensional:", p.eccentricity_ratio, rpm(omega));
    let mut tb = Table::new(&["term", "f_x / F₀", "f_y / F₀", "error est."]);
    for (k, m) in t.terms.iter().enumerate() {
        tb.row(vec![
            m.name(),
            format!("{:.5}", t.coefficients[0][k]),
            format!("{:.5}", t.coefficients[1][k]),
            format!("{:.1e}", t.error_estimate[0][k].max(t.error_estimate[1][k])),
        ]);
    }
    print!("{}", tb.render());
    let _ = Monomial([0; 4]);
    Ok(())
}
