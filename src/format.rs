//! How numbers are written in messages: with their significant digits, whatever their
//! size (a step limit of 2.5e-10 s is not "0.00000 s"). A leaf module: it imports nothing
//! of the project.

/// `value` with `digits` significant digits: fixed notation from 1e-4 to 1e7, else
/// scientific (`2.500e-10`).
pub fn significant(value: f64, digits: usize) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    let digits = digits.max(1);
    let magnitude = value.abs().log10().floor() as i32;
    if !(-4..7).contains(&magnitude) {
        return format!("{value:.*e}", digits - 1);
    }
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    format!("{value:.decimals$}")
}

/// The known word nearest to `word`, if one is near enough to be what was meant (a
/// misspelt key: `kk` for `k`, `stiffnes` for `stiffness`).
pub fn nearest<'a>(word: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    known
        .into_iter()
        .map(|k| (strsim::jaro_winkler(word, k), k))
        .filter(|(score, _)| *score >= 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, k)| k)
}

/// `unknown key 'WORD'`, with the nearest known key where there is one.
pub fn unknown_key<'a>(word: &str, known: impl IntoIterator<Item = &'a str>) -> String {
    match nearest(word, known) {
        Some(k) => format!("unknown key '{word}' (did you mean '{k}'?)"),
        None => format!("unknown key '{word}'"),
    }
}

#[cfg(test)]
mod tests {
    use super::{nearest, significant};

    #[test]
    fn a_misspelt_key_finds_the_one_meant_and_a_foreign_one_none() {
        let known = ["k", "c", "k_lateral", "travel_m", "stop_k"];
        assert_eq!(nearest("kk", known), Some("k"));
        assert_eq!(nearest("travel", known), Some("travel_m"));
        assert_eq!(nearest("k_laterl", known), Some("k_lateral"));
        assert_eq!(nearest("colour", known), None);
    }

    #[test]
    fn numbers_keep_their_significant_digits_at_any_size() {
        assert_eq!(significant(0.00375, 4), "0.003750");
        assert_eq!(significant(2.5e-10, 4), "2.500e-10");
        assert_eq!(significant(0.125, 4), "0.1250");
        assert_eq!(significant(130000.0, 4), "130000");
        assert_eq!(significant(-62.83, 4), "-62.83");
        assert_eq!(significant(3.2e12, 3), "3.20e12");
        assert_eq!(significant(0.0, 4), "0");
    }
}
