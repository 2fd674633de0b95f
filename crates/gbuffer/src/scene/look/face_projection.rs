//! `face_shadow_projection`: gives a face material's primitives the head projection as
//! their second UV set and reads the face shadow map through it.

use super::auto::{rest_vertices, uv_set_1_user, FaceProjection, HeadFrame};
use crate::scene::Scene;

/// Applies `projection` to material `m` (after the look's toon data and heads are in place).
pub(super) fn apply(scene: &mut Scene, m: usize, projection: FaceProjection) -> Result<(), String> {
    projection.check()?;
    let material = &scene.materials[m];
    let toon = material
        .toon
        .as_ref()
        .filter(|t| t.face_sdf.is_some())
        .ok_or("face_shadow_projection needs a face_shadow_map")?;
    let head_name = toon
        .head
        .clone()
        .ok_or("face_shadow_projection needs a head")?;
    let head = scene
        .heads
        .iter()
        .find(|h| h.name == head_name)
        .ok_or_else(|| format!("face_shadow_projection: no head {head_name:?}"))?;
    let frame = HeadFrame::of_head(scene, head);
    if let Some(slot) = uv_set_1_user(&scene.materials[m]) {
        return Err(format!(
            "face_shadow_projection writes UV set 1, which the material's {slot} reads"
        ));
    }
    let mut done = vec![false; scene.primitives.len()];
    for i in 0..scene.instances.len() {
        let instance = scene.instances[i];
        if scene.primitives[instance.primitive].material != m || done[instance.primitive] {
            continue;
        }
        done[instance.primitive] = true;
        let uvs: Vec<[f32; 2]> = rest_vertices(scene, &instance)
            .into_iter()
            .map(|(p, _)| projection.uv(frame.to_head_space(p).to_array()))
            .collect();
        for (v, uv) in scene.primitives[instance.primitive]
            .vertices
            .iter_mut()
            .zip(uvs)
        {
            v.uv1 = uv;
        }
    }
    if let Some(sdf) = scene.materials[m]
        .toon
        .as_mut()
        .and_then(|t| t.face_sdf.as_mut())
    {
        sdf.tex_coord = 1;
    }
    Ok(())
}
