//! Text from files and arguments made safe to print: control characters (NUL, ESC, a newline inside a value) are shown escaped.

use std::borrow::Cow;

/// Whether `c` would act on a terminal instead of showing: the C0/C1
/// controls (NUL, ESC, BEL, CR...) and the bidirectional overrides that
/// reorder what follows them.
fn acts_on_terminal(c: char) -> bool {
    c.is_control() || matches!(c, '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
}

/// `text` with every character that would act on a terminal written as an
/// escape (`\n`, `\r`, `\u{1b}`), so a world name holding an ESC sequence
/// or a NUL prints as text. Newlines (and tabs) are kept as they are when
/// `lines` is set: the text is meant to span lines.
pub(crate) fn printable(text: &str, lines: bool) -> Cow<'_, str> {
    let kept = |c: char| lines && matches!(c, '\n' | '\t');
    if !text.chars().any(|c| acts_on_terminal(c) && !kept(c)) {
        return Cow::Borrowed(text);
    }
    let mut shown = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        match c {
            c if kept(c) || !acts_on_terminal(c) => shown.push(c),
            '\n' => shown.push_str("\\n"),
            '\r' => shown.push_str("\\r"),
            '\t' => shown.push_str("\\t"),
            c => shown.extend(c.escape_unicode()),
        }
    }
    Cow::Owned(shown)
}

#[cfg(test)]
mod tests {
    use super::printable;

    #[test]
    fn escape_sequences_and_nul_print_as_text() {
        assert_eq!(
            printable("a\u{1b}[31mred\u{0}b", false),
            "a\\u{1b}[31mred\\u{0}b"
        );
        assert_eq!(printable("x\u{202e}y", false), "x\\u{202e}y");
    }

    #[test]
    fn newlines_are_kept_only_in_text_meant_to_span_lines() {
        assert_eq!(printable("one\ntwo\r", false), "one\\ntwo\\r");
        assert_eq!(printable("one\ntwo\r", true), "one\ntwo\\r");
    }

    #[test]
    fn plain_text_is_not_copied() {
        assert!(matches!(
            printable("Ωmega: plain", false),
            std::borrow::Cow::Borrowed(_)
        ));
    }
}
