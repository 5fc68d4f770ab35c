//! Values as error messages show them: control characters escaped (a refused value never
//! drives the terminal it is echoed to) and long lists cut after a few entries (an error stays
//! a line, not 100 kB).

use std::fmt::Display;

/// Entries a list in an error message shows before it is cut.
pub const LIST_SHOWN: usize = 8;

/// `text` with every control character except a line break and a tab written as `\u{..}`
/// (ESC as `\u{1b}`), so that printing it cannot move the cursor, recolour or retitle a
/// terminal.
pub fn escaped(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() && c != '\n' && c != '\t' {
            out.push_str(&format!("\\u{{{:x}}}", u32::from(c)));
        } else {
            out.push(c);
        }
    }
    out
}

/// The most characters of one word (a run of non-blank characters) an error message shows.
pub const WORD_SHOWN: usize = 100;

/// `message` with every word longer than [`WORD_SHOWN`] characters cut to its start, "..." and
/// its length: a value quoted from a file (a 10 kB string, a 300-digit number) stays short.
pub fn cut_words(message: &str) -> String {
    if message.len() <= WORD_SHOWN {
        return message.to_string();
    }
    let mut out = String::with_capacity(message.len().min(4 * WORD_SHOWN));
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        let count = word.chars().count();
        if count <= WORD_SHOWN {
            out.push_str(word);
        } else {
            out.extend(word.chars().take(WORD_SHOWN));
            out.push_str(&format!("... ({count} characters)"));
        }
        word.clear();
    };
    for c in message.chars() {
        if c.is_whitespace() {
            flush(&mut word, &mut out);
            out.push(c);
        } else {
            word.push(c);
        }
    }
    flush(&mut word, &mut out);
    out
}

/// The first [`LIST_SHOWN`] of `items` joined by ", ", and "and N more" if there are more.
pub fn cut_list<T: Display>(items: &[T]) -> String {
    let mut out: Vec<String> = items.iter().take(LIST_SHOWN).map(T::to_string).collect();
    if items.len() > LIST_SHOWN {
        out.push(format!("and {} more", items.len() - LIST_SHOWN));
    }
    out.join(", ")
}

/// [`cut_list`] in brackets, like a `{:?}` of numbers: `[1, 2, ..., and 3 more]`.
pub fn cut_brackets<T: Display>(items: &[T]) -> String {
    format!("[{}]", cut_list(items))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_are_escaped_and_text_kept() {
        assert_eq!(
            escaped("a\u{1b}[31mred\u{7}\r\u{9b}é\tok\n"),
            "a\\u{1b}[31mred\\u{7}\\u{d}\\u{9b}é\tok\n"
        );
        assert!(
            !escaped("\u{1b}]0;title\u{7}")
                .chars()
                .any(|c| c == '\u{1b}')
        );
    }

    #[test]
    fn long_words_are_cut() {
        let m = cut_words(&format!("value \"{}\" refused", "x".repeat(10_000)));
        assert!(m.len() < 200, "{m}");
        assert!(
            m.contains("(10002 characters)") && m.ends_with(" refused"),
            "{m}"
        );
        assert_eq!(cut_words("short"), "short");
    }

    #[test]
    fn long_lists_are_cut_with_a_count_of_the_rest() {
        let names: Vec<String> = (0..10_008).map(|i| format!("ir{i}")).collect();
        let shown = cut_list(&names);
        assert_eq!(
            shown,
            "ir0, ir1, ir2, ir3, ir4, ir5, ir6, ir7, and 10000 more"
        );
        assert_eq!(cut_list(&["a", "b"]), "a, b");
        assert_eq!(
            cut_brackets(&[1; 9]),
            "[1, 1, 1, 1, 1, 1, 1, 1, and 1 more]"
        );
        assert_eq!(cut_brackets::<u8>(&[]), "[]");
    }
}
