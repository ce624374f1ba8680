//! How much compute a reproduction spends: `tiny` runs in CI in seconds and only checks the
//! pipeline end to end; `full` is the thesis' protocol (or as close as this machine allows,
//! as each report says) and is run once to produce the committed report.

use serde::{Deserialize, Serialize};

/// A compute budget.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Budget {
    /// Seconds: pipeline check (CI).
    Tiny,
    /// Minutes: a reduced protocol for iterating on a laptop.
    Small,
    /// The thesis protocol.
    Full,
}

impl std::str::FromStr for Budget {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "tiny" => Ok(Budget::Tiny),
            "small" => Ok(Budget::Small),
            "full" => Ok(Budget::Full),
            other => Err(format!("unknown budget '{other}' (tiny, small or full)")),
        }
    }
}

impl Budget {
    /// Picks the value for this budget.
    pub fn pick<T>(self, tiny: T, small: T, full: T) -> T {
        match self {
            Budget::Tiny => tiny,
            Budget::Small => small,
            Budget::Full => full,
        }
    }
}
