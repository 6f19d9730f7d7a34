//! The report layer: figures ([`plot`]) and the self-contained HTML page ([`html`]).
//!
//! No physics and no printing here. The modules refer to each other only through `super::`
//! so that a test can include this directory with `#[path = "../src/report/mod.rs"] mod report;`.

pub mod html;
pub mod plot;

/// A figure id is a file stem: non-empty, ASCII letters, digits, `-`, `_` and `.`, and not
/// starting with `.`.
pub(crate) fn check_id(id: &str) -> anyhow::Result<()> {
    let ok = !id.is_empty()
        && !id.starts_with('.')
        && id
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
    anyhow::ensure!(
        ok,
        "figure id {id:?} is not a plain file stem (letters, digits, '-', '_', '.')"
    );
    Ok(())
}
