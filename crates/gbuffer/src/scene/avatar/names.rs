//! Enums that files spell as a fixed set of strings.

/// An enum written in VRM files as one of a fixed set of strings.
pub trait VrmEnum: Copy + PartialEq + Sized + 'static {
    /// Every value with its spelling in files.
    const NAMES: &'static [(&'static str, Self)];

    /// The value's spelling in files.
    fn vrm_name(self) -> &'static str {
        Self::NAMES
            .iter()
            .find(|(_, v)| *v == self)
            .map_or("?", |(n, _)| n)
    }

    /// The value spelled `name`, if any (exact match).
    fn from_vrm_name(name: &str) -> Option<Self> {
        Self::NAMES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
    }

    /// The accepted spellings, for messages.
    fn expected() -> String {
        let names: Vec<&str> = Self::NAMES.iter().map(|(n, _)| *n).collect();
        names.join(", ")
    }
}
