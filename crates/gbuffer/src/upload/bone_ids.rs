//! The humanoid bone of every drawn vertex, for the ID pass: the bone whose node (or whose
//! nearest ancestor's node) carries the vertex's largest skin weight, or the instance's own
//! node for rigid meshes. Value `HumanBone as u32 + 1`, 0 for none (not an avatar, or no
//! humanoid bone above the node).
//!
//! The table is indexed the way the ID pass's vertex shader fetches: `gl_VertexIndex` (the
//! draw's vertex offset included) plus the instance row's base (`InstanceData::ids.w`):
//! rest-vertex draws read the rest-aligned part, deformed draws the part aligned with the
//! posed vertex buffer, which follows it.

use crate::scene::Scene;

/// Per node, the humanoid bone id of the node or its nearest ancestor (0 = none).
fn node_bones(scene: &Scene) -> Vec<u32> {
    let mut own = vec![0u32; scene.nodes.len()];
    if let Some(avatar) = &scene.avatar {
        for b in &avatar.humanoid.bones {
            if let Some(slot) = own.get_mut(b.node) {
                *slot = b.bone as u32 + 1;
            }
        }
    }
    (0..scene.nodes.len())
        .map(|mut n| {
            let mut hops = 0;
            loop {
                if own[n] != 0 || hops > scene.nodes.len() {
                    return own[n];
                }
                match scene.nodes[n].parent {
                    Some(p) if p < scene.nodes.len() => n = p,
                    _ => return 0,
                }
                hops += 1;
            }
        })
        .collect()
}

/// The bone ids of instance `i`'s vertices, in its primitive's vertex order.
fn instance_bones(scene: &Scene, i: usize, bones: &[u32]) -> Vec<u32> {
    let inst = &scene.instances[i];
    let Some(p) = scene.primitives.get(inst.primitive) else {
        return Vec::new();
    };
    let rigid = bones.get(inst.node).copied().unwrap_or(0);
    let skin = inst.skin.and_then(|s| scene.skins.get(s));
    match (skin, &p.skin) {
        (Some(skin), Some(weights)) => weights
            .joints
            .iter()
            .zip(&weights.weights)
            .map(|(joints, w)| {
                let heaviest = (0..joints.len())
                    .max_by(|&a, &b| w[a].total_cmp(&w[b]))
                    .unwrap_or(0);
                skin.joints
                    .get(joints[heaviest] as usize)
                    .and_then(|&node| bones.get(node).copied())
                    .unwrap_or(rigid)
            })
            .collect(),
        _ => vec![rigid; p.vertices.len()],
    }
}

/// The bone table and, per `Scene::instances` entry, the base its draws add to the vertex
/// index. `deformed` lists `(instance, first posed vertex)` of the deformed instances;
/// `rest_vertices` is the length of the rest vertex buffer; `first_vertex[p]` is primitive
/// `p`'s first rest vertex.
pub fn bone_table(
    scene: &Scene,
    first_vertex: &[u32],
    rest_vertices: usize,
    deformed: &[(usize, u32)],
) -> (Vec<u32>, Vec<u32>) {
    let bones = node_bones(scene);
    let mut table = vec![0u32; rest_vertices];
    for (i, inst) in scene.instances.iter().enumerate() {
        let Some(&first) = first_vertex.get(inst.primitive) else {
            continue;
        };
        for (k, b) in instance_bones(scene, i, &bones).into_iter().enumerate() {
            if let Some(slot) = table.get_mut(first as usize + k) {
                *slot = b;
            }
        }
    }
    let mut base = vec![0u32; scene.instances.len()];
    for &(i, dst) in deformed {
        let ids = instance_bones(scene, i, &bones);
        let start = rest_vertices + dst as usize;
        if table.len() < start + ids.len() {
            table.resize(start + ids.len(), 0);
        }
        table[start..start + ids.len()].copy_from_slice(&ids);
        if let Some(b) = base.get_mut(i) {
            *b = rest_vertices as u32;
        }
    }
    (table, base)
}
