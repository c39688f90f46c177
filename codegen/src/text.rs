//! Numbers and values as they appear in the XML, the documentation and the generated code.

use fmu_core::{Kind, Start};

/// Shortest text that parses back to the same f64 (exponent form for small and large values).
pub fn real(x: f64) -> String {
    format!("{x:?}")
}

/// `Some(x)` or `None` as Rust source, `x` as [`real`] writes it.
pub fn optional_real(x: Option<f64>) -> String {
    x.map_or("None".to_string(), |x| format!("Some({})", real(x)))
}

/// A start value's attribute text; `None` for [`Start::None`].
pub fn start_text(s: Start) -> Option<String> {
    match s {
        Start::None => None,
        Start::Real(x) => Some(real(x)),
        Start::Integer(i) => Some(i.to_string()),
        Start::Boolean(b) => Some(b.to_string()),
    }
}

/// A min/max attribute: an integer for Integer variables, a real otherwise.
pub fn limit_text(kind: Kind, x: f64) -> String {
    if kind == Kind::Integer {
        format!("{}", x as i64)
    } else {
        real(x)
    }
}

/// Text safe inside HTML elements and attributes.
pub fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_are_shortest_and_exact() {
        assert_eq!(real(1.0), "1.0");
        assert_eq!(real(8.333333333333333e-05), "8.333333333333333e-5");
        assert_eq!(real(1e-300).parse::<f64>(), Ok(1e-300));
        assert_eq!(limit_text(Kind::Integer, 3.0), "3");
        assert_eq!(limit_text(Kind::Real, 3.0), "3.0");
        assert_eq!(start_text(Start::Boolean(true)).as_deref(), Some("true"));
        assert_eq!(start_text(Start::None), None);
        assert_eq!(
            html_escape("a<b & \"c\">"),
            "a&lt;b &amp; &quot;c&quot;&gt;"
        );
    }
}
