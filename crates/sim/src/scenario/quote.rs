//! Values quoted in error messages, kept short: a message must fit on a screen whatever the
//! file holds (a 1 MB string or a 300-digit number is shown by its start, not whole).

/// The most characters of a value an error quotes.
pub const MAX_QUOTE: usize = ares_rng::shown::WORD_SHOWN;

/// A number as an error shows it: plain when of ordinary size, in scientific notation when
/// huge or tiny (`1e308`, not 309 digits).
pub fn number(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-4..1e9).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// `text` cut to at most [`MAX_QUOTE`] characters, with "..." and the full length when cut.
pub fn text(text: &str) -> String {
    let count = text.chars().count();
    if count <= MAX_QUOTE {
        return text.to_string();
    }
    let head: String = text.chars().take(MAX_QUOTE).collect();
    format!("{head}... ({count} characters)")
}

/// `message` with every run of more than [`MAX_QUOTE`] non-blank characters cut (see
/// [`text`]): the last guard before a message is shown, whatever produced it.
pub fn message(message: &str) -> String {
    ares_rng::shown::cut_words(message)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_stay_short() {
        assert_eq!(number(1e308), "1e308");
        assert_eq!(number(0.05), "0.05");
        assert_eq!(number(-3.0), "-3");
        assert_eq!(number(1e-300), "1e-300");
        assert_eq!(number(f64::NAN), "NaN");
    }

    #[test]
    fn long_words_are_cut() {
        let long = "x".repeat(1_000_000);
        let m = message(&format!("name {long:?} is not allowed"));
        assert!(m.len() < 200, "{m}");
        assert!(m.ends_with("is not allowed"), "{m}");
        assert_eq!(message("short"), "short");
    }
}
