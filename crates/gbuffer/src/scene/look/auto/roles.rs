//! Material roles and the naming rules that suggest them (VRoid 0.x and 1.0 names, common
//! English and romanised Japanese part names).

use std::fmt;

/// What part of a character a material draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    /// The face skin (gets the SDF face shadow).
    Face,
    /// Body skin.
    Skin,
    /// Eye white, iris, pupil or eye highlight.
    Eye,
    /// Eyebrows (drawn through the fringe).
    Eyebrow,
    /// Eyelashes and eye lines.
    Eyelash,
    /// Mouth, teeth and tongue.
    Mouth,
    /// Hair (gets the highlight band).
    Hair,
    /// Clothes and shoes.
    Cloth,
    /// Accessories: ribbons, hats, glasses, bags, logos.
    Accessory,
}

impl Role {
    /// Every role, in the order reports list them.
    pub const ALL: [Role; 9] = [
        Role::Face,
        Role::Skin,
        Role::Eye,
        Role::Eyebrow,
        Role::Eyelash,
        Role::Mouth,
        Role::Hair,
        Role::Cloth,
        Role::Accessory,
    ];

    /// The role's name as look files and reports write it.
    pub fn name(self) -> &'static str {
        match self {
            Role::Face => "face",
            Role::Skin => "skin",
            Role::Eye => "eye",
            Role::Eyebrow => "eyebrow",
            Role::Eyelash => "eyelash",
            Role::Mouth => "mouth",
            Role::Hair => "hair",
            Role::Cloth => "cloth",
            Role::Accessory => "accessory",
        }
    }

    /// Whether the part sits on the head (its vertices follow the head bone).
    pub fn on_head(self) -> bool {
        matches!(
            self,
            Role::Face | Role::Eye | Role::Eyebrow | Role::Eyelash | Role::Mouth | Role::Hair
        )
    }
}

impl fmt::Display for Role {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One naming rule: a role and the lower-case name fragments that suggest it (a fragment
/// written `=word` must be a whole word of the name: `Eye`, `L_eye`, not `Eyeline`).
struct NameRule {
    role: Role,
    fragments: &'static [&'static str],
}

/// The rules, most specific first: VRoid 1.0 names the eyebrow `FaceBrow_00_FACE`, so the
/// part rules must be tried before the plain `face` rule, and `EyeWhite` before `eye`.
const RULES: &[NameRule] = &[
    NameRule {
        role: Role::Eyebrow,
        fragments: &["facebrow", "eyebrow", "brow", "mayu"],
    },
    NameRule {
        role: Role::Eyelash,
        fragments: &["eyelash", "faceeyeline", "eyeline", "lash", "matsuge"],
    },
    NameRule {
        role: Role::Eye,
        fragments: &[
            "eyewhite",
            "eyeiris",
            "eyehighlight",
            "eyeextra",
            "iris",
            "pupil",
            "sclera",
            "hitomi",
            "shirome",
            "_eye",
            "eye_",
            "eyes",
            "=eye",
        ],
    },
    NameRule {
        role: Role::Mouth,
        fragments: &["facemouth", "mouth", "teeth", "tooth", "tongue", "kuchi"],
    },
    NameRule {
        role: Role::Hair,
        fragments: &[
            "_hair", "hair", "bangs", "fringe", "ponytail", "twintail", "ahoge", "kami",
        ],
    },
    NameRule {
        role: Role::Face,
        fragments: &["face", "kao"],
    },
    NameRule {
        role: Role::Cloth,
        fragments: &[
            "_cloth", "cloth", "tops", "bottoms", "onepiece", "shoes", "shoe", "shirt", "skirt",
            "pants", "jacket", "dress", "sock", "glove", "uniform", "costume", "coat", "boots",
        ],
    },
    NameRule {
        role: Role::Skin,
        fragments: &["_skin", "skin", "body", "hada"],
    },
    NameRule {
        role: Role::Accessory,
        fragments: &[
            "accessory",
            "ribbon",
            "hat",
            "glasses",
            "earring",
            "necklace",
            "logo",
            "backpack",
            "bag",
            "wing",
            "badge",
            "collar",
            "acce",
        ],
    },
];

/// A name rule that matched: the role, the fragment and the name it was found in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NameMatch {
    /// The suggested role.
    pub role: Role,
    /// The fragment that matched (lower case).
    pub fragment: &'static str,
    /// The name it matched in, as written.
    pub name: String,
}

/// The roles the name suggests, most specific first; empty when no rule matches. A VRoid
/// suffix (`_SKIN`, `_HAIR`, `_CLOTH`, `_FACE`, `_EYE`) overrides the generic fragments of
/// the same family (`N00_000_00_Face_00_SKIN` is the face: the part name wins over the
/// suffix, which only says which texture atlas the material uses).
pub fn roles_from_name(name: &str) -> Vec<NameMatch> {
    let lower = name.to_ascii_lowercase();
    let tokens: Vec<&str> = lower
        .split(|c: char| !c.is_ascii_alphabetic())
        .filter(|t| !t.is_empty())
        .collect();
    let mut found: Vec<NameMatch> = Vec::new();
    for rule in RULES {
        if found.iter().any(|m| m.role == rule.role) {
            continue;
        }
        let hit = |f: &&&str| match f.strip_prefix('=') {
            Some(word) => tokens.contains(&word),
            None => lower.contains(**f),
        };
        if let Some(fragment) = rule.fragments.iter().find(hit) {
            let fragment = fragment.trim_start_matches('=');
            found.push(NameMatch {
                role: rule.role,
                fragment,
                name: name.to_string(),
            });
        }
    }
    drop_implied(&mut found);
    found
}

/// Removes matches that a more specific match explains: `FaceBrow` also contains `face`,
/// `EyeWhite_00_EYE` also `_eye`, `Face_00_SKIN` also `skin`, `HairBack_00_HAIR` is one
/// hair match. Only genuinely different parts (`HairFace`? `BodyHair`?) stay ambiguous.
fn drop_implied(found: &mut Vec<NameMatch>) {
    let has = |found: &[NameMatch], role: Role| found.iter().any(|m| m.role == role);
    let face_part = [Role::Eyebrow, Role::Eyelash, Role::Eye, Role::Mouth]
        .into_iter()
        .any(|r| has(found, r));
    if face_part {
        // The part's name contains "face" (VRoid's FaceBrow, FaceMouth, `_FACE` suffix).
        found.retain(|m| m.role != Role::Face && m.role != Role::Skin);
    }
    if has(found, Role::Face) {
        // `Face_00_SKIN`: the face uses the skin atlas.
        found.retain(|m| m.role != Role::Skin);
    }
    if has(found, Role::Cloth) || has(found, Role::Hair) || has(found, Role::Accessory) {
        // `Body` in a clothing name is the body atlas ("Tops_01_CLOTH" in "Body" meshes).
        found.retain(|m| !(m.role == Role::Skin && m.fragment == "body"));
    }
    if has(found, Role::Eye) {
        found.retain(|m| m.role != Role::Eyelash || m.fragment != "eyeline");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn roles(name: &str) -> Vec<Role> {
        roles_from_name(name).into_iter().map(|m| m.role).collect()
    }

    #[test]
    fn vroid_0x_names() {
        assert_eq!(roles("F00_000_00_FaceMouth_00"), vec![Role::Mouth]);
        assert_eq!(roles("F00_000_00_EyeWhite_00"), vec![Role::Eye]);
        assert_eq!(roles("F00_000_00_EyeIris_00"), vec![Role::Eye]);
        assert_eq!(roles("F00_000_00_EyeHighlight_00"), vec![Role::Eye]);
        assert_eq!(roles("F00_000_00_FaceBrow_00"), vec![Role::Eyebrow]);
        assert_eq!(roles("F00_000_00_FaceEyeline_00"), vec![Role::Eyelash]);
        assert_eq!(roles("F00_000_00_FaceEyelash_00"), vec![Role::Eyelash]);
        assert_eq!(roles("F00_000_00_Face_00"), vec![Role::Face]);
        assert_eq!(roles("F00_000_00_Body_00"), vec![Role::Skin]);
        assert_eq!(roles("F00_000_Hair_00"), vec![Role::Hair]);
        assert_eq!(roles("F00_000_00_HairBack_00"), vec![Role::Hair]);
        assert_eq!(roles("F00_001_01_Tops_01"), vec![Role::Cloth]);
    }

    #[test]
    fn vroid_1_0_names_with_atlas_suffixes() {
        assert_eq!(
            roles("N00_000_00_Face_00_SKIN (Instance)"),
            vec![Role::Face]
        );
        assert_eq!(
            roles("N00_000_00_Body_00_SKIN (Instance)"),
            vec![Role::Skin]
        );
        assert_eq!(
            roles("N00_000_00_FaceMouth_00_FACE (Instance)"),
            vec![Role::Mouth]
        );
        assert_eq!(
            roles("N00_000_00_FaceBrow_00_FACE (Instance)"),
            vec![Role::Eyebrow]
        );
        assert_eq!(
            roles("N00_000_00_FaceEyeline_00_FACE (Instance)"),
            vec![Role::Eyelash]
        );
        assert_eq!(
            roles("N00_000_00_EyeWhite_00_EYE (Instance)"),
            vec![Role::Eye]
        );
        assert_eq!(
            roles("N00_000_00_EyeIris_00_EYE (Instance)"),
            vec![Role::Eye]
        );
        assert_eq!(
            roles("N00_000_00_HairBack_00_HAIR (Instance)"),
            vec![Role::Hair]
        );
        assert_eq!(
            roles("N00_000_Hair_00_HAIR_01 (Instance)"),
            vec![Role::Hair]
        );
        assert_eq!(
            roles("N00_002_03_Tops_01_CLOTH (Instance)"),
            vec![Role::Cloth]
        );
        assert_eq!(
            roles("N00_010_01_Onepiece_00_CLOTH (Instance)"),
            vec![Role::Cloth]
        );
        assert_eq!(
            roles("N00_008_01_Shoes_01_CLOTH (Instance)"),
            vec![Role::Cloth]
        );
    }

    #[test]
    fn other_naming() {
        assert_eq!(roles("Face"), vec![Role::Face]);
        assert_eq!(roles("Body"), vec![Role::Skin]);
        assert_eq!(roles("GodotLogo"), vec![Role::Accessory]);
        assert_eq!(roles("Backpack"), vec![Role::Accessory]);
        assert_eq!(roles("mat_kami_front"), vec![Role::Hair]);
        assert_eq!(roles("Skirt"), vec![Role::Cloth]);
        assert_eq!(roles("Eye"), vec![Role::Eye]);
        assert_eq!(roles("eye.L"), vec![Role::Eye]);
        assert!(roles("Eyepatch").is_empty());
        assert!(roles("material 3").is_empty());
        assert!(roles("ScrollX").is_empty());
    }

    #[test]
    fn ambiguous_names_keep_every_candidate() {
        // A hair clip drawn with the face atlas: hair and accessory are both named.
        let r = roles("HairRibbon");
        assert!(
            r.contains(&Role::Hair) && r.contains(&Role::Accessory),
            "{r:?}"
        );
        let r = roles("BodyHair");
        assert_eq!(r, vec![Role::Hair]);
        let r = roles("FaceHair");
        assert!(r.contains(&Role::Hair) && r.contains(&Role::Face), "{r:?}");
    }
}
