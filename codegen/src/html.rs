//! documentation/index.html: the model's template with the shared style sheet, the heading (the
//! FMU's name, description, FMI version, version and GUID), the default experiment, the log
//! categories and the variable table filled in.

use std::fmt::Write as _;

use fmu_core::categories::LOG_CATEGORIES;
use fmu_core::Start;

use crate::spec::{Checked, Spec, VariableSpec};
use crate::text::{html_escape, limit_text, real, start_text};
use crate::SpecError;

/// The style sheet every FMU's documentation shares (`{{style}}` in the template).
pub const STYLE: &str = "<style>\n\
body { font-family: sans-serif; max-width: 70em; margin: 2em auto; line-height: 1.4; }\n\
table { border-collapse: collapse; font-size: 0.9em; }\n\
td, th { border-bottom: 1px solid #ddd; padding: 0.2em 0.5em; text-align: left; vertical-align: top; }\n\
tr.desc td { border-bottom: 1px solid #999; color: #444; font-size: 0.95em; }\n\
code, .eq { font-family: monospace; }\n\
.eq { background: #f6f6f6; padding: 0.4em 0.8em; display: block; white-space: pre; }\n\
</style>";

/// The header row of the variable table.
const VARIABLE_TABLE_HEADER: &str = "<tr><th>#</th><th>name</th><th>vr</th><th>type</th><th>causality</th><th>variability</th><th>start</th><th>unit</th><th>display unit</th><th>range</th></tr>\n";

/// The filled-in template; every placeholder must occur in it: `{{style}}` in the head,
/// `{{heading}}` at the top of the body (the template's text goes on with the paragraph of the
/// FMI version and GUID), `{{default_experiment}}`, and `{{interface}}` on a line of its own (the
/// log categories and the variable table).
pub fn documentation_html(
    checked: &Checked,
    template: &str,
    version: &str,
    guid: &str,
) -> Result<String, SpecError> {
    let spec = &checked.spec;
    let mut rows = String::new();
    // FMI 2.0 indices count the scalars; arrays (FMI 3.0 only) are listed without one.
    let mut index = 0;
    for (v, start) in spec.variable.iter().zip(&checked.starts) {
        let shown = if v.is_array() {
            "FMI 3.0".to_string()
        } else {
            index += 1;
            index.to_string()
        };
        variable_rows(&mut rows, spec, &shown, v, *start);
    }
    let e = &spec.model.default_experiment;
    let experiment = format!(
        "start {} s, stop {} s, communication step {} s ({} Hz), relative tolerance {}",
        real(e.start),
        real(e.stop),
        real(e.step),
        (1.0 / e.step).round(),
        real(e.tolerance)
    );
    let categories: String = LOG_CATEGORIES
        .iter()
        .map(|c| {
            format!(
                "<li><code>{}</code>: {}</li>\n",
                c.name,
                html_escape(c.description)
            )
        })
        .collect();
    // What every FMU's page starts with.
    let heading = format!(
        "<h1>{}.fmu</h1>\n<p>{}.</p>\n<p>FMI 2.0 Co-Simulation, version {version}, GUID <code>{guid}</code>.",
        html_escape(&spec.model.name),
        html_escape(&spec.model.description)
    );
    // The sections every FMU's page has: its log categories and its variable table.
    let interface = format!(
        "<h2>Log categories</h2>\n<ul>\n{categories}</ul>\n\n<h2>Variables</h2>\n<table>\n{VARIABLE_TABLE_HEADER}{rows}</table>\n"
    );
    let mut html = template.to_string();
    for (key, value) in [
        ("{{style}}", STYLE),
        ("{{interface}}\n", interface.as_str()),
        ("{{heading}}", heading.as_str()),
        ("{{default_experiment}}", experiment.as_str()),
    ] {
        if !html.contains(key) {
            return Err(SpecError::new(
                "documentation.html",
                format!("has no {key} placeholder"),
            ));
        }
        html = html.replace(key, value);
    }
    Ok(html)
}

/// A variable's table row and the row of its description.
fn variable_rows(rows: &mut String, spec: &Spec, index: &str, v: &VariableSpec, start: Start) {
    let range = match (v.min, v.max) {
        (None, None) => String::new(),
        (lo, hi) => format!(
            "[{}, {}]",
            lo.map_or("-inf".into(), |x| limit_text(v.kind, x)),
            hi.map_or("+inf".into(), |x| limit_text(v.kind, x))
        ),
    };
    writeln!(
        rows,
        "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
        index,
        html_escape(&v.name),
        v.vr,
        v.dimension
            .as_ref()
            .map_or(v.kind.to_string(), |d| format!("{}[{d}]", v.kind)),
        v.causality,
        v.variability,
        start_text(start).unwrap_or_else(|| "(calculated)".into()),
        html_escape(v.unit.as_deref().unwrap_or("")),
        html_escape(&display_text(spec, v, start)),
        html_escape(&range),
    )
    .expect("write to String");
    writeln!(
        rows,
        "<tr class=\"desc\"><td></td><td colspan=\"9\">{}</td></tr>",
        html_escape(&v.description)
    )
    .expect("write to String");
}

/// The display unit, with the start value converted to it ("rpm = 1797.0 rpm").
fn display_text(spec: &Spec, v: &VariableSpec, start: Start) -> String {
    let Some(d) = &v.display_unit else {
        return String::new();
    };
    let Some(unit) = spec.unit.iter().find(|u| Some(&u.name) == v.unit.as_ref()) else {
        return String::new();
    };
    let Some(du) = unit.display.iter().find(|x| &x.name == d) else {
        return String::new();
    };
    match start {
        Start::Real(x) => format!("{d} = {} {d}", real(x * du.factor + du.offset)),
        _ => d.clone(),
    }
}
