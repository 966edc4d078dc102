//! Text in plots: the label markup (`δ_R`, `φ_{R0}`, `m^3`), an estimate of its width in the
//! font the SVG names (DejaVu Sans, the sans-serif of Debian's fontconfig), word wrapping, and
//! its SVG form.

/// The font family every text element names.
pub const FONT: &str = "DejaVu Sans, Verdana, sans-serif";

/// Size of a sub- or superscript relative to its text.
const SCRIPT_SCALE: f64 = 0.75;

/// One run of text: normal (0), subscript (-1) or superscript (+1).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Run {
    pub text: String,
    pub shift: i8,
}

/// Splits a label into runs: `_x` / `_{xy}` is a subscript, `^x` / `^{xy}` a superscript, where
/// `x` is a run of letters and digits; `\\c` is a literal `c`; anything else is literal (a lone
/// `_` stays).
pub fn runs(label: &str) -> Vec<Run> {
    let mut out: Vec<Run> = Vec::new();
    let mut push = |text: String, shift: i8| {
        if text.is_empty() {
            return;
        }
        match out.last_mut() {
            Some(r) if r.shift == shift => r.text.push_str(&text),
            _ => out.push(Run { text, shift }),
        }
    };
    let chars: Vec<char> = label.chars().collect();
    let mut i = 0;
    let mut plain = String::new();
    while i < chars.len() {
        let c = chars[i];
        if c == '\\'
            && let Some(&next) = chars.get(i + 1)
        {
            plain.push(next);
            i += 2;
            continue;
        }
        let shift = match c {
            '_' => -1,
            '^' => 1,
            _ => 0,
        };
        let next = chars.get(i + 1).copied();
        if shift != 0 && next == Some('{') {
            if let Some(close) = chars[i + 2..].iter().position(|&c| c == '}') {
                push(std::mem::take(&mut plain), 0);
                push(chars[i + 2..i + 2 + close].iter().collect(), shift);
                i += close + 3;
                continue;
            }
        } else if shift != 0 && next.is_some_and(char::is_alphanumeric) {
            let len = chars[i + 1..].iter().take_while(|c| c.is_alphanumeric()).count();
            push(std::mem::take(&mut plain), 0);
            push(chars[i + 1..i + 1 + len].iter().collect(), shift);
            i += len + 1;
            continue;
        }
        plain.push(c);
        i += 1;
    }
    push(plain, 0);
    out
}

/// The advance width of `c` in DejaVu Sans, in ems (rounded up; unknown characters 0.7).
fn advance(c: char) -> f64 {
    match c {
        ' ' | '.' | ',' | '\'' | '!' | 'i' | 'j' | 'l' | 'I' | 'J' | '|' | ':' | ';' => 0.34,
        'f' | 't' | 'r' | '(' | ')' | '[' | ']' | '{' | '}' | '-' | '/' | '\\' => 0.42,
        'm' | 'w' | 'M' | 'W' | '%' | '—' | 'Ω' => 1.0,
        'A'..='Z' => 0.78,
        '0'..='9' | 'a'..='z' | '_' | '°' | '"' => 0.64,
        '=' | '+' | '−' | '×' | '<' | '>' | '≤' | '≥' | '~' | '±' => 0.84,
        'α'..='ω' => 0.68,
        '⁰'..='⁹' | '¹' | '²' | '³' | '⁻' => 0.42,
        _ => 0.72,
    }
}

/// The width of a label drawn at `size` px (markup applied).
pub fn width(label: &str, size: f64) -> f64 {
    runs(label)
        .iter()
        .map(|r| {
            let s = if r.shift == 0 { size } else { size * SCRIPT_SCALE };
            r.text.chars().map(advance).sum::<f64>() * s
        })
        .sum()
}

/// `label` broken into lines no wider than `max` px at `size` (at spaces; a word wider than a
/// line is cut).
pub fn wrap(label: &str, size: f64, max: f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in label.split(' ') {
        let candidate = if line.is_empty() { word.to_string() } else { format!("{line} {word}") };
        if width(&candidate, size) <= max {
            line = candidate;
            continue;
        }
        if !line.is_empty() {
            lines.push(std::mem::take(&mut line));
        }
        let mut rest = word.to_string();
        while width(&rest, size) > max {
            let mut cut = String::new();
            for c in rest.chars() {
                if width(&format!("{cut}{c}"), size) > max && !cut.is_empty() {
                    break;
                }
                cut.push(c);
            }
            rest = rest[cut.len()..].to_string();
            lines.push(cut);
        }
        line = rest;
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(line);
    }
    lines
}

/// XML-escaped text.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The SVG content of a label at `size` px: runs as `tspan`s shifted by `dy`.
pub fn svg_content(label: &str, size: f64) -> String {
    let mut out = String::new();
    let mut offset = 0.0;
    for r in runs(label) {
        let dy = match r.shift {
            -1 => 0.25 * size,
            1 => -0.4 * size,
            _ => 0.0,
        };
        let (move_by, fs) = (dy - offset, if r.shift == 0 { size } else { size * SCRIPT_SCALE });
        let text = &r.text;
        if r.shift == 0 && offset == 0.0 {
            out.push_str(&escape(text));
        } else {
            out.push_str(&format!(
                "<tspan dy=\"{move_by:.1}\" font-size=\"{fs:.1}\">{}</tspan>",
                escape(text)
            ));
        }
        offset = dy;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_splits_scripts() {
        let r = runs("δ_R and φ_{R0} in m^3, a_b_c");
        let texts: Vec<(&str, i8)> = r.iter().map(|r| (r.text.as_str(), r.shift)).collect();
        assert_eq!(
            texts,
            [("δ", 0), ("R", -1), (" and φ", 0), ("R0", -1), (" in m", 0), ("3", 1), (", a", 0), ("bc", -1)]
        );
        assert_eq!(runs("a_ b"), [Run { text: "a_ b".into(), shift: 0 }]);
        assert_eq!(runs("dexterity\\_fraction"), [Run { text: "dexterity_fraction".into(), shift: 0 }]);
        assert!(svg_content("x<y", 12.0).contains("x&lt;y"));
    }

    #[test]
    fn wrap_fits_and_cuts_long_words() {
        let lines = wrap("a very long title that does not fit on one line at all", 16.0, 200.0);
        assert!(lines.len() > 1 && lines.iter().all(|l| width(l, 16.0) <= 200.0));
        let long = wrap(&"x".repeat(100), 16.0, 100.0);
        assert!(long.len() > 5 && long.iter().all(|l| width(l, 16.0) <= 100.0));
    }
}
