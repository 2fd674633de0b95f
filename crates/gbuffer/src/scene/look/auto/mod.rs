//! The automatic toon look: infers each material's role (face, skin, eye, eyebrow,
//! eyelash, mouth, hair, cloth, accessory) from its name, the humanoid and the
//! first-person annotations, and finds the head frame, so that sumi's toon models can be
//! put on any avatar. `write_look` turns the result into an ordinary look file. See
//! `docs/auto-look.md`.

mod evidence;
mod head_frame;
mod projection;
mod rest_geometry;
mod roles;
mod write;

pub use evidence::Evidence;
pub use head_frame::HeadFrame;
pub use projection::{uv_set_1_user, FaceProjection};
pub use rest_geometry::{head_space_triangles, rest_vertices, HeadSpaceTriangles};
pub use roles::{roles_from_name, NameMatch, Role};
pub use write::{write_look, LookImages, AUTO_HEAD};

use crate::scene::Scene;

/// Above this share of its weight on the head a material is a head part.
pub const HEAD_PART_SHARE: f32 = 0.9;
/// Below this share a material is a body part.
pub const BODY_PART_SHARE: f32 = 0.1;

/// The role inferred for one material, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialRole {
    /// Index into `Scene::materials`.
    pub material: usize,
    /// The material's name.
    pub name: String,
    /// The role; `None` when the evidence is missing or contradictory (the material keeps
    /// its authored look and the report says why rather than guessing).
    pub role: Option<Role>,
    /// The roles the evidence allowed (one when decided).
    pub candidates: Vec<Role>,
    /// Why, in words.
    pub reason: String,
    /// The measured facts.
    pub evidence: Evidence,
}

/// The roles of every material and the head frame.
#[derive(Debug, Clone, PartialEq)]
pub struct AutoLook {
    /// The head frame, or why there is none.
    pub head: Result<HeadFrame, String>,
    /// One entry per material of the scene, in order.
    pub materials: Vec<MaterialRole>,
}

impl AutoLook {
    /// Infers the roles of `scene`'s materials (rest pose, no device needed).
    pub fn infer(scene: &Scene) -> AutoLook {
        let head = HeadFrame::of(scene);
        let evidence = evidence::gather(scene, head.as_ref().ok());
        let materials = scene
            .materials
            .iter()
            .zip(evidence)
            .enumerate()
            .map(|(i, (m, e))| decide(i, &m.name, e))
            .collect();
        AutoLook { head, materials }
    }

    /// The materials given `role`.
    pub fn with_role(&self, role: Role) -> impl Iterator<Item = &MaterialRole> {
        self.materials.iter().filter(move |m| m.role == Some(role))
    }

    /// What falls back and why: a missing head frame or face material, undecided
    /// materials. Each line names the feature and the reason; none stops a render.
    pub fn fallbacks(&self) -> Vec<String> {
        let mut out = Vec::new();
        let faces = self.with_role(Role::Face).count();
        match (&self.head, faces) {
            (Err(why), 0) => out.push(format!(
                "face shadow map: not made ({why}, and no material has the face role)"
            )),
            (Err(why), _) => out.push(format!(
                "face shadow map: not made ({why}); the face material is drawn with the \
                 body model instead of the SDF face model"
            )),
            (Ok(_), 0) => out.push(
                "face shadow map: not made (no material has the face role); set a \
                 material's model to \"face\" in the look file to choose one"
                    .into(),
            ),
            (Ok(_), _) => {}
        }
        if self.with_role(Role::Hair).count() == 0 {
            out.push("hair highlight band: not made (no material has the hair role)".into());
        }
        for m in &self.materials {
            if matches!(m.role, Some(Role::Eyebrow | Role::Eyelash)) && m.evidence.transparent {
                out.push(format!(
                    "material {:?} ({}): transparent (BLEND), so the forward pass draws it after \
                     the G-buffer and the fringe hides it; only opaque and masked eyebrows show \
                     through the fringe",
                    m.name,
                    m.role.map_or("", Role::name)
                ));
            }
        }
        for m in self.materials.iter().filter(|m| m.role.is_none()) {
            if m.evidence.vertices > 0 {
                out.push(format!(
                    "material {:?}: keeps its authored look ({})",
                    m.name, m.reason
                ));
            }
        }
        out
    }
}

/// Decides one material's role from its name rules and its evidence.
fn decide(material: usize, name: &str, evidence: Evidence) -> MaterialRole {
    let mut matches = roles_from_name(name);
    let mut from = format!("material name {name:?}");
    if matches.is_empty() {
        for mesh in &evidence.mesh_names {
            matches = roles_from_name(mesh);
            if !matches.is_empty() {
                from = format!("mesh name {mesh:?}");
                break;
            }
        }
    }
    let head_share = evidence
        .head_share
        .or(evidence.third_person_only.then_some(1.0));
    let place = place_words(head_share, &evidence);
    let result = |role: Option<Role>, candidates: Vec<Role>, reason: String| MaterialRole {
        material,
        name: name.to_string(),
        role,
        candidates,
        reason,
        evidence: evidence.clone(),
    };
    if evidence.vertices == 0 {
        return result(None, vec![], "no mesh draws it".into());
    }
    let named: Vec<Role> = matches.iter().map(|m| m.role).collect();
    let fragments: Vec<String> = matches
        .iter()
        .map(|m| format!("{:?}", m.fragment))
        .collect();
    let fits = |role: Role| match head_share {
        Some(s) if role.on_head() => s >= 0.5,
        // Skin and accessories are found anywhere (ears and neck, hats); clothes are not
        // wholly on the head.
        Some(s) if role == Role::Cloth => s <= HEAD_PART_SHARE,
        _ => true,
    };
    match named.as_slice() {
        [] => match head_share {
            Some(s) if s < BODY_PART_SHARE => result(
                Some(Role::Cloth),
                vec![Role::Cloth],
                format!(
                    "no name rule matches; {place}, so a body part: cloth (skin and cloth \
                     are shaded alike)"
                ),
            ),
            Some(_) => result(
                None,
                vec![Role::Face, Role::Hair, Role::Accessory],
                format!("no name rule matches and {place}: face, hair or accessory?"),
            ),
            None => result(
                None,
                vec![],
                "no name rule matches and there is no head frame to place it".into(),
            ),
        },
        [role] if fits(*role) => result(
            Some(*role),
            vec![*role],
            format!("{from} contains {}; {place}", fragments[0]),
        ),
        [role] => result(
            None,
            vec![*role],
            format!(
                "{from} contains {} ({role}), but {place}: the name and the geometry disagree",
                fragments[0]
            ),
        ),
        many => {
            let fitting: Vec<Role> = many.iter().copied().filter(|r| fits(*r)).collect();
            let list = many.iter().map(|r| r.name()).collect::<Vec<_>>().join(", ");
            if let [role] = fitting.as_slice() {
                result(
                    Some(*role),
                    vec![*role],
                    format!("{from} names {list}; {place}, which only {role} fits"),
                )
            } else {
                result(
                    None,
                    many.to_vec(),
                    format!("{from} names {list} and {place}: ambiguous"),
                )
            }
        }
    }
}

/// Words for where a material sits.
fn place_words(head_share: Option<f32>, evidence: &Evidence) -> String {
    match (evidence.head_share, head_share) {
        (Some(s), _) => format!("{:.0}% of its weight is on the head", s * 100.0),
        (None, Some(_)) => "its mesh is hidden from the first person (a head part)".into(),
        (None, None) => "no head frame to place it".into(),
    }
}

#[cfg(test)]
mod tests;
