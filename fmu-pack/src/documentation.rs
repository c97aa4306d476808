//! The FMU's documentation/index.html: the prose of the template in documentation/ with its
//! `<!-- VARIABLES -->` marker replaced by the parameter and output tables generated from the
//! variable table (`railwagon::fmi2::variables`), so the shipped page cannot drift from
//! modelDescription.xml.

use railwagon::fmi2::variables::{self, Type, Variable};

/// Where the tables go in the template.
pub const MARKER: &str = "<!-- VARIABLES -->";

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn unit(row: &Variable) -> String {
    match row.ty {
        Type::Real(Some(t)) => match t.display_unit {
            Some(d) => format!("{} (display {d})", t.unit.name),
            None => t.unit.name.to_string(),
        },
        _ => String::new(),
    }
}

fn bound(row: &Variable, value: Option<f64>) -> String {
    match (row.ty, value) {
        (Type::Integer, Some(v)) => format!("{}", v as i64),
        (_, Some(v)) => variables::format_real(v),
        (_, None) => String::new(),
    }
}

/// The tables of every parameter and output, as HTML.
pub fn tables() -> String {
    let rows = variables::variables();
    let mut out = String::from(
        "<h2>Parameters</h2>\n<table border=\"1\" cellpadding=\"3\">\n\
         <tr><th>name</th><th>type</th><th>unit</th><th>start</th><th>min</th><th>max</th><th>meaning</th></tr>\n",
    );
    for row in rows.iter().filter(|r| !r.is_output()) {
        out.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&row.name),
            row.ty.element(),
            escape(&unit(row)),
            escape(&variables::start_text(row).unwrap_or_default()),
            bound(row, row.min),
            bound(row, row.max),
            escape(&row.description)
        ));
    }
    out.push_str(
        "</table>\n<h2>Outputs</h2>\n<table border=\"1\" cellpadding=\"3\">\n\
         <tr><th>name</th><th>type</th><th>unit</th><th>meaning</th></tr>\n",
    );
    for row in rows.iter().filter(|r| r.is_output()) {
        out.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&row.name),
            row.ty.element(),
            escape(&unit(row)),
            escape(&row.description)
        ));
    }
    out.push_str("</table>\n");
    out
}

/// The page: `template` with the marker replaced, or an error if the marker is missing.
pub fn page(template: &str) -> Result<String, String> {
    if !template.contains(MARKER) {
        return Err(format!(
            "documentation/index.html has no {MARKER} marker for the variable tables"
        ));
    }
    Ok(template.replace(MARKER, &tables()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_variable_is_in_the_page() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let template = std::fs::read_to_string(root.join("documentation/index.html")).unwrap();
        let html = page(&template).unwrap();
        for row in variables::variables() {
            assert!(
                html.contains(&format!("<td>{}</td>", escape(&row.name))),
                "{} missing",
                row.name
            );
        }
        assert!(!html.contains(MARKER));
    }
}
