//! The VRM 1.0 humanoid bones, their parents, which are required, and the 0.x spellings.
//! The table follows `VRMC_vrm-1.0/humanoid.md` and the 0.x bone list of `0.0/README.md`.

use super::names::VrmEnum;

/// A humanoid bone, by its VRM 1.0 name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum HumanBone {
    /// `hips`.
    Hips,
    /// `spine`.
    Spine,
    /// `chest`.
    Chest,
    /// `upperChest`.
    UpperChest,
    /// `neck`.
    Neck,
    /// `head`.
    Head,
    /// `leftEye`.
    LeftEye,
    /// `rightEye`.
    RightEye,
    /// `jaw`.
    Jaw,
    /// `leftUpperLeg`.
    LeftUpperLeg,
    /// `leftLowerLeg`.
    LeftLowerLeg,
    /// `leftFoot`.
    LeftFoot,
    /// `leftToes`.
    LeftToes,
    /// `rightUpperLeg`.
    RightUpperLeg,
    /// `rightLowerLeg`.
    RightLowerLeg,
    /// `rightFoot`.
    RightFoot,
    /// `rightToes`.
    RightToes,
    /// `leftShoulder`.
    LeftShoulder,
    /// `leftUpperArm`.
    LeftUpperArm,
    /// `leftLowerArm`.
    LeftLowerArm,
    /// `leftHand`.
    LeftHand,
    /// `rightShoulder`.
    RightShoulder,
    /// `rightUpperArm`.
    RightUpperArm,
    /// `rightLowerArm`.
    RightLowerArm,
    /// `rightHand`.
    RightHand,
    /// `leftThumbMetacarpal`.
    LeftThumbMetacarpal,
    /// `leftThumbProximal`.
    LeftThumbProximal,
    /// `leftThumbDistal`.
    LeftThumbDistal,
    /// `leftIndexProximal`.
    LeftIndexProximal,
    /// `leftIndexIntermediate`.
    LeftIndexIntermediate,
    /// `leftIndexDistal`.
    LeftIndexDistal,
    /// `leftMiddleProximal`.
    LeftMiddleProximal,
    /// `leftMiddleIntermediate`.
    LeftMiddleIntermediate,
    /// `leftMiddleDistal`.
    LeftMiddleDistal,
    /// `leftRingProximal`.
    LeftRingProximal,
    /// `leftRingIntermediate`.
    LeftRingIntermediate,
    /// `leftRingDistal`.
    LeftRingDistal,
    /// `leftLittleProximal`.
    LeftLittleProximal,
    /// `leftLittleIntermediate`.
    LeftLittleIntermediate,
    /// `leftLittleDistal`.
    LeftLittleDistal,
    /// `rightThumbMetacarpal`.
    RightThumbMetacarpal,
    /// `rightThumbProximal`.
    RightThumbProximal,
    /// `rightThumbDistal`.
    RightThumbDistal,
    /// `rightIndexProximal`.
    RightIndexProximal,
    /// `rightIndexIntermediate`.
    RightIndexIntermediate,
    /// `rightIndexDistal`.
    RightIndexDistal,
    /// `rightMiddleProximal`.
    RightMiddleProximal,
    /// `rightMiddleIntermediate`.
    RightMiddleIntermediate,
    /// `rightMiddleDistal`.
    RightMiddleDistal,
    /// `rightRingProximal`.
    RightRingProximal,
    /// `rightRingIntermediate`.
    RightRingIntermediate,
    /// `rightRingDistal`.
    RightRingDistal,
    /// `rightLittleProximal`.
    RightLittleProximal,
    /// `rightLittleIntermediate`.
    RightLittleIntermediate,
    /// `rightLittleDistal`.
    RightLittleDistal,
}

/// One row of the bone table.
struct Row {
    bone: HumanBone,
    name: &'static str,
    v0_name: &'static str,
    parent: Option<HumanBone>,
    required_v1: bool,
    required_v0: bool,
    needs_parent: bool,
}

const fn row(
    bone: HumanBone,
    name: &'static str,
    v0_name: &'static str,
    parent: Option<HumanBone>,
    flags: [bool; 3],
) -> Row {
    Row {
        bone,
        name,
        v0_name,
        parent,
        required_v1: flags[0],
        required_v0: flags[1],
        needs_parent: flags[2],
    }
}

/// Every bone in declaration order: `[required in 1.0, required in 0.x, needs its parent]`.
#[rustfmt::skip]
const TABLE: [Row; 55] = [
    row(HumanBone::Hips, "hips", "hips", None, [true, true, false]),
    row(HumanBone::Spine, "spine", "spine", Some(HumanBone::Hips), [true, true, false]),
    row(HumanBone::Chest, "chest", "chest", Some(HumanBone::Spine), [false, true, false]),
    row(HumanBone::UpperChest, "upperChest", "upperChest", Some(HumanBone::Chest), [false, false, true]),
    row(HumanBone::Neck, "neck", "neck", Some(HumanBone::UpperChest), [false, true, false]),
    row(HumanBone::Head, "head", "head", Some(HumanBone::Neck), [true, true, false]),
    row(HumanBone::LeftEye, "leftEye", "leftEye", Some(HumanBone::Head), [false, false, false]),
    row(HumanBone::RightEye, "rightEye", "rightEye", Some(HumanBone::Head), [false, false, false]),
    row(HumanBone::Jaw, "jaw", "jaw", Some(HumanBone::Head), [false, false, false]),
    row(HumanBone::LeftUpperLeg, "leftUpperLeg", "leftUpperLeg", Some(HumanBone::Hips), [true, true, false]),
    row(HumanBone::LeftLowerLeg, "leftLowerLeg", "leftLowerLeg", Some(HumanBone::LeftUpperLeg), [true, true, false]),
    row(HumanBone::LeftFoot, "leftFoot", "leftFoot", Some(HumanBone::LeftLowerLeg), [true, true, false]),
    row(HumanBone::LeftToes, "leftToes", "leftToes", Some(HumanBone::LeftFoot), [false, false, false]),
    row(HumanBone::RightUpperLeg, "rightUpperLeg", "rightUpperLeg", Some(HumanBone::Hips), [true, true, false]),
    row(HumanBone::RightLowerLeg, "rightLowerLeg", "rightLowerLeg", Some(HumanBone::RightUpperLeg), [true, true, false]),
    row(HumanBone::RightFoot, "rightFoot", "rightFoot", Some(HumanBone::RightLowerLeg), [true, true, false]),
    row(HumanBone::RightToes, "rightToes", "rightToes", Some(HumanBone::RightFoot), [false, false, false]),
    row(HumanBone::LeftShoulder, "leftShoulder", "leftShoulder", Some(HumanBone::UpperChest), [false, false, false]),
    row(HumanBone::LeftUpperArm, "leftUpperArm", "leftUpperArm", Some(HumanBone::LeftShoulder), [true, true, false]),
    row(HumanBone::LeftLowerArm, "leftLowerArm", "leftLowerArm", Some(HumanBone::LeftUpperArm), [true, true, false]),
    row(HumanBone::LeftHand, "leftHand", "leftHand", Some(HumanBone::LeftLowerArm), [true, true, false]),
    row(HumanBone::RightShoulder, "rightShoulder", "rightShoulder", Some(HumanBone::UpperChest), [false, false, false]),
    row(HumanBone::RightUpperArm, "rightUpperArm", "rightUpperArm", Some(HumanBone::RightShoulder), [true, true, false]),
    row(HumanBone::RightLowerArm, "rightLowerArm", "rightLowerArm", Some(HumanBone::RightUpperArm), [true, true, false]),
    row(HumanBone::RightHand, "rightHand", "rightHand", Some(HumanBone::RightLowerArm), [true, true, false]),
    row(HumanBone::LeftThumbMetacarpal, "leftThumbMetacarpal", "leftThumbProximal", Some(HumanBone::LeftHand), [false, false, false]),
    row(HumanBone::LeftThumbProximal, "leftThumbProximal", "leftThumbIntermediate", Some(HumanBone::LeftThumbMetacarpal), [false, false, true]),
    row(HumanBone::LeftThumbDistal, "leftThumbDistal", "leftThumbDistal", Some(HumanBone::LeftThumbProximal), [false, false, true]),
    row(HumanBone::LeftIndexProximal, "leftIndexProximal", "leftIndexProximal", Some(HumanBone::LeftHand), [false, false, false]),
    row(HumanBone::LeftIndexIntermediate, "leftIndexIntermediate", "leftIndexIntermediate", Some(HumanBone::LeftIndexProximal), [false, false, true]),
    row(HumanBone::LeftIndexDistal, "leftIndexDistal", "leftIndexDistal", Some(HumanBone::LeftIndexIntermediate), [false, false, true]),
    row(HumanBone::LeftMiddleProximal, "leftMiddleProximal", "leftMiddleProximal", Some(HumanBone::LeftHand), [false, false, false]),
    row(HumanBone::LeftMiddleIntermediate, "leftMiddleIntermediate", "leftMiddleIntermediate", Some(HumanBone::LeftMiddleProximal), [false, false, true]),
    row(HumanBone::LeftMiddleDistal, "leftMiddleDistal", "leftMiddleDistal", Some(HumanBone::LeftMiddleIntermediate), [false, false, true]),
    row(HumanBone::LeftRingProximal, "leftRingProximal", "leftRingProximal", Some(HumanBone::LeftHand), [false, false, false]),
    row(HumanBone::LeftRingIntermediate, "leftRingIntermediate", "leftRingIntermediate", Some(HumanBone::LeftRingProximal), [false, false, true]),
    row(HumanBone::LeftRingDistal, "leftRingDistal", "leftRingDistal", Some(HumanBone::LeftRingIntermediate), [false, false, true]),
    row(HumanBone::LeftLittleProximal, "leftLittleProximal", "leftLittleProximal", Some(HumanBone::LeftHand), [false, false, false]),
    row(HumanBone::LeftLittleIntermediate, "leftLittleIntermediate", "leftLittleIntermediate", Some(HumanBone::LeftLittleProximal), [false, false, true]),
    row(HumanBone::LeftLittleDistal, "leftLittleDistal", "leftLittleDistal", Some(HumanBone::LeftLittleIntermediate), [false, false, true]),
    row(HumanBone::RightThumbMetacarpal, "rightThumbMetacarpal", "rightThumbProximal", Some(HumanBone::RightHand), [false, false, false]),
    row(HumanBone::RightThumbProximal, "rightThumbProximal", "rightThumbIntermediate", Some(HumanBone::RightThumbMetacarpal), [false, false, true]),
    row(HumanBone::RightThumbDistal, "rightThumbDistal", "rightThumbDistal", Some(HumanBone::RightThumbProximal), [false, false, true]),
    row(HumanBone::RightIndexProximal, "rightIndexProximal", "rightIndexProximal", Some(HumanBone::RightHand), [false, false, false]),
    row(HumanBone::RightIndexIntermediate, "rightIndexIntermediate", "rightIndexIntermediate", Some(HumanBone::RightIndexProximal), [false, false, true]),
    row(HumanBone::RightIndexDistal, "rightIndexDistal", "rightIndexDistal", Some(HumanBone::RightIndexIntermediate), [false, false, true]),
    row(HumanBone::RightMiddleProximal, "rightMiddleProximal", "rightMiddleProximal", Some(HumanBone::RightHand), [false, false, false]),
    row(HumanBone::RightMiddleIntermediate, "rightMiddleIntermediate", "rightMiddleIntermediate", Some(HumanBone::RightMiddleProximal), [false, false, true]),
    row(HumanBone::RightMiddleDistal, "rightMiddleDistal", "rightMiddleDistal", Some(HumanBone::RightMiddleIntermediate), [false, false, true]),
    row(HumanBone::RightRingProximal, "rightRingProximal", "rightRingProximal", Some(HumanBone::RightHand), [false, false, false]),
    row(HumanBone::RightRingIntermediate, "rightRingIntermediate", "rightRingIntermediate", Some(HumanBone::RightRingProximal), [false, false, true]),
    row(HumanBone::RightRingDistal, "rightRingDistal", "rightRingDistal", Some(HumanBone::RightRingIntermediate), [false, false, true]),
    row(HumanBone::RightLittleProximal, "rightLittleProximal", "rightLittleProximal", Some(HumanBone::RightHand), [false, false, false]),
    row(HumanBone::RightLittleIntermediate, "rightLittleIntermediate", "rightLittleIntermediate", Some(HumanBone::RightLittleProximal), [false, false, true]),
    row(HumanBone::RightLittleDistal, "rightLittleDistal", "rightLittleDistal", Some(HumanBone::RightLittleIntermediate), [false, false, true]),
];

impl HumanBone {
    /// Every bone, hips first, parents before children.
    pub fn all() -> impl Iterator<Item = HumanBone> {
        TABLE.iter().map(|r| r.bone)
    }

    fn row(self) -> &'static Row {
        &TABLE[self as usize]
    }

    /// The VRM 1.0 name.
    pub fn name(self) -> &'static str {
        self.row().name
    }

    /// The VRM 0.x name (differs for the thumbs: 0.x `ThumbProximal`, `ThumbIntermediate`,
    /// `ThumbDistal` are 1.0 `ThumbMetacarpal`, `ThumbProximal`, `ThumbDistal`).
    pub fn v0_name(self) -> &'static str {
        self.row().v0_name
    }

    /// The bone spelled `name` in VRM 1.0.
    pub fn from_name(name: &str) -> Option<HumanBone> {
        TABLE.iter().find(|r| r.name == name).map(|r| r.bone)
    }

    /// The bone spelled `name` in VRM 0.x.
    pub fn from_v0_name(name: &str) -> Option<HumanBone> {
        TABLE.iter().find(|r| r.v0_name == name).map(|r| r.bone)
    }

    /// The parent bone in the humanoid hierarchy (`None` for hips). When that bone is
    /// absent, the bone's parent is the nearest present one above it.
    pub fn parent(self) -> Option<HumanBone> {
        self.row().parent
    }

    /// Whether the bone is required in VRM 1.0 (`v0` false) or VRM 0.x (`v0` true).
    pub fn required(self, v0: bool) -> bool {
        if v0 {
            self.row().required_v0
        } else {
            self.row().required_v1
        }
    }

    /// Whether the bone may exist only when its parent bone exists (`upperChest`, the finger
    /// bones past the first).
    pub fn needs_parent(self) -> bool {
        self.row().needs_parent
    }
}

impl VrmEnum for HumanBone {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("hips", HumanBone::Hips),
        ("spine", HumanBone::Spine),
        ("chest", HumanBone::Chest),
        ("upperChest", HumanBone::UpperChest),
        ("neck", HumanBone::Neck),
        ("head", HumanBone::Head),
        ("leftEye", HumanBone::LeftEye),
        ("rightEye", HumanBone::RightEye),
        ("jaw", HumanBone::Jaw),
        ("leftUpperLeg", HumanBone::LeftUpperLeg),
        ("leftLowerLeg", HumanBone::LeftLowerLeg),
        ("leftFoot", HumanBone::LeftFoot),
        ("leftToes", HumanBone::LeftToes),
        ("rightUpperLeg", HumanBone::RightUpperLeg),
        ("rightLowerLeg", HumanBone::RightLowerLeg),
        ("rightFoot", HumanBone::RightFoot),
        ("rightToes", HumanBone::RightToes),
        ("leftShoulder", HumanBone::LeftShoulder),
        ("leftUpperArm", HumanBone::LeftUpperArm),
        ("leftLowerArm", HumanBone::LeftLowerArm),
        ("leftHand", HumanBone::LeftHand),
        ("rightShoulder", HumanBone::RightShoulder),
        ("rightUpperArm", HumanBone::RightUpperArm),
        ("rightLowerArm", HumanBone::RightLowerArm),
        ("rightHand", HumanBone::RightHand),
        ("leftThumbMetacarpal", HumanBone::LeftThumbMetacarpal),
        ("leftThumbProximal", HumanBone::LeftThumbProximal),
        ("leftThumbDistal", HumanBone::LeftThumbDistal),
        ("leftIndexProximal", HumanBone::LeftIndexProximal),
        ("leftIndexIntermediate", HumanBone::LeftIndexIntermediate),
        ("leftIndexDistal", HumanBone::LeftIndexDistal),
        ("leftMiddleProximal", HumanBone::LeftMiddleProximal),
        ("leftMiddleIntermediate", HumanBone::LeftMiddleIntermediate),
        ("leftMiddleDistal", HumanBone::LeftMiddleDistal),
        ("leftRingProximal", HumanBone::LeftRingProximal),
        ("leftRingIntermediate", HumanBone::LeftRingIntermediate),
        ("leftRingDistal", HumanBone::LeftRingDistal),
        ("leftLittleProximal", HumanBone::LeftLittleProximal),
        ("leftLittleIntermediate", HumanBone::LeftLittleIntermediate),
        ("leftLittleDistal", HumanBone::LeftLittleDistal),
        ("rightThumbMetacarpal", HumanBone::RightThumbMetacarpal),
        ("rightThumbProximal", HumanBone::RightThumbProximal),
        ("rightThumbDistal", HumanBone::RightThumbDistal),
        ("rightIndexProximal", HumanBone::RightIndexProximal),
        ("rightIndexIntermediate", HumanBone::RightIndexIntermediate),
        ("rightIndexDistal", HumanBone::RightIndexDistal),
        ("rightMiddleProximal", HumanBone::RightMiddleProximal),
        (
            "rightMiddleIntermediate",
            HumanBone::RightMiddleIntermediate,
        ),
        ("rightMiddleDistal", HumanBone::RightMiddleDistal),
        ("rightRingProximal", HumanBone::RightRingProximal),
        ("rightRingIntermediate", HumanBone::RightRingIntermediate),
        ("rightRingDistal", HumanBone::RightRingDistal),
        ("rightLittleProximal", HumanBone::RightLittleProximal),
        (
            "rightLittleIntermediate",
            HumanBone::RightLittleIntermediate,
        ),
        ("rightLittleDistal", HumanBone::RightLittleDistal),
    ];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_in_declaration_order_and_parents_come_first() {
        for (i, row) in TABLE.iter().enumerate() {
            assert_eq!(row.bone as usize, i, "{}", row.name);
            if let Some(p) = row.parent {
                assert!((p as usize) < i, "{}", row.name);
            }
        }
        assert_eq!(
            HumanBone::from_v0_name("leftThumbProximal"),
            Some(HumanBone::LeftThumbMetacarpal)
        );
        assert_eq!(
            HumanBone::from_v0_name("leftThumbIntermediate"),
            Some(HumanBone::LeftThumbProximal)
        );
        assert_eq!(HumanBone::from_v0_name("leftThumbMetacarpal"), None);
        assert_eq!(
            HumanBone::from_name("rightLittleDistal"),
            Some(HumanBone::RightLittleDistal)
        );
    }
}
