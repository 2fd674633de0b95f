//! The head frame the automatic look uses: the head node and the face's front and right
//! vectors, from the humanoid head bone (or a head frame the model already has).

use crate::scene::{Head, HumanBone, Scene};
use glam::{Mat4, Vec3};

/// Where the head is and which way it faces.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadFrame {
    /// The node the frame follows.
    pub node: usize,
    /// That node's name (what the look file's `[[heads]]` entry names).
    pub node_name: String,
    /// Front in the node's local space (unit).
    pub local_front: Vec3,
    /// The character's right in the node's local space (unit).
    pub local_right: Vec3,
    /// The head node's rest-pose world position.
    pub origin: Vec3,
    /// World-space unit front, horizontal.
    pub front: Vec3,
    /// World-space unit right (the character's right), horizontal.
    pub right: Vec3,
    /// Where the frame came from, for reports.
    pub source: String,
}

impl HeadFrame {
    /// The frame of `scene`: the humanoid head bone with the avatar's facing, else the first
    /// head frame the model (toon extension) gives; `Err` says why there is none.
    pub fn of(scene: &Scene) -> Result<HeadFrame, String> {
        if let Some(avatar) = &scene.avatar {
            if let Some(node) = avatar.humanoid.node(HumanBone::Head) {
                let front = horizontal(scene.front).unwrap_or(Vec3::Z);
                let right = front.cross(Vec3::Y).normalize();
                let world = scene.nodes[node].world;
                return Ok(HeadFrame::new(
                    scene,
                    node,
                    to_local(&world, front),
                    to_local(&world, right),
                    "the humanoid head bone".into(),
                ));
            }
        }
        if let Some(head) = scene.heads.first() {
            return Ok(HeadFrame::of_head(scene, head));
        }
        Err(match &scene.avatar {
            Some(_) => "the humanoid has no head bone".into(),
            None => "the model is not a VRM avatar and has no head frame".into(),
        })
    }

    /// The frame of one of the scene's head frames.
    pub fn of_head(scene: &Scene, head: &Head) -> HeadFrame {
        HeadFrame::new(
            scene,
            head.node,
            head.local_front.normalize_or_zero(),
            head.local_right.normalize_or_zero(),
            format!("the model's head frame {:?}", head.name),
        )
    }

    fn new(
        scene: &Scene,
        node: usize,
        local_front: Vec3,
        local_right: Vec3,
        source: String,
    ) -> HeadFrame {
        let world = scene.nodes[node].world;
        let (front, right) = world_axes(&world, local_front, local_right);
        HeadFrame {
            node,
            node_name: scene.nodes[node].name.clone(),
            local_front,
            local_right,
            origin: world.w_axis.truncate(),
            front,
            right,
            source,
        }
    }

    /// A world-space point in head space: x along the right, y up, z along the front.
    pub fn to_head_space(&self, p: Vec3) -> Vec3 {
        let d = p - self.origin;
        let up = self.front.cross(self.right).normalize_or_zero() * -1.0;
        Vec3::new(d.dot(self.right), d.dot(up), d.dot(self.front))
    }

    /// A world-space direction in head space.
    pub fn dir_to_head_space(&self, v: Vec3) -> Vec3 {
        let up = self.front.cross(self.right).normalize_or_zero() * -1.0;
        Vec3::new(v.dot(self.right), v.dot(up), v.dot(self.front))
    }
}

/// `v` without its vertical part, normalised; `None` when it is vertical.
fn horizontal(v: Vec3) -> Option<Vec3> {
    let h = Vec3::new(v.x, 0.0, v.z);
    (h.length() > 1e-6).then(|| h.normalize())
}

/// A world direction in the local space of a node whose world transform is `world`.
fn to_local(world: &Mat4, v: Vec3) -> Vec3 {
    let (_, rotation, _) = world.to_scale_rotation_translation();
    (rotation.inverse() * v).normalize_or_zero()
}

/// World front and right of local axes, made horizontal and orthogonal.
fn world_axes(world: &Mat4, local_front: Vec3, local_right: Vec3) -> (Vec3, Vec3) {
    let (_, rotation, _) = world.to_scale_rotation_translation();
    let front = horizontal(rotation * local_front).unwrap_or(Vec3::Z);
    let right = front.cross(Vec3::Y).normalize();
    let authored = rotation * local_right;
    // Keep the authored handedness: a head frame may name the other side as right.
    if authored.dot(right) < 0.0 {
        (front, -right)
    } else {
        (front, right)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_space_axes_for_a_character_facing_plus_z() {
        let frame = HeadFrame {
            node: 0,
            node_name: "head".into(),
            local_front: Vec3::Z,
            local_right: -Vec3::X,
            origin: Vec3::new(0.0, 1.5, 0.0),
            front: Vec3::Z,
            right: -Vec3::X,
            source: String::new(),
        };
        let p = frame.to_head_space(Vec3::new(-0.1, 1.6, 0.05));
        assert!((p - Vec3::new(0.1, 0.1, 0.05)).length() < 1e-6, "{p}");
        assert_eq!(frame.dir_to_head_space(Vec3::Y), Vec3::Y);
    }
}
