//! A tiny GLB writer for tests: quads as separate nodes, meshes and materials.
#![allow(dead_code)]

/// A GLB of axis-aligned quads facing +Z, one node (`<name>Node`), mesh and material
/// (`<name>_mat`) each, plus an empty `HeadNode` at (0, 0.5, 0).
pub fn quads_glb(quads: &[(&str, [f32; 3], f32, f32)]) -> Vec<u8> {
    let materials: Vec<String> = quads
        .iter()
        .map(|(n, ..)| format!(r#"{{"name":"{n}_mat"}}"#))
        .collect();
    quads_glb_with_materials(quads, &materials)
}

/// [`quads_glb`] with the glTF JSON of each quad's material given (one per quad, in order).
pub fn quads_glb_with_materials(
    quads: &[(&str, [f32; 3], f32, f32)],
    materials: &[String],
) -> Vec<u8> {
    let mut bin: Vec<u8> = Vec::new();
    let mut accessors = Vec::new();
    let mut views = Vec::new();
    let mut meshes = Vec::new();
    let mut push = |bytes: Vec<u8>, target: u32| {
        views.push(format!(
            r#"{{"buffer":0,"byteOffset":{},"byteLength":{},"target":{target}}}"#,
            bin.len(),
            bytes.len()
        ));
        bin.extend_from_slice(&bytes);
        views.len() - 1
    };
    for (i, (_, c, hw, hh)) in quads.iter().enumerate() {
        let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
        let positions: Vec<f32> = corners
            .iter()
            .flat_map(|(sx, sy)| [c[0] + sx * hw, c[1] + sy * hh, c[2]])
            .collect();
        let normals: Vec<f32> = (0..4).flat_map(|_| [0.0, 0.0, 1.0]).collect();
        let indices: Vec<u16> = vec![0, 1, 2, 0, 2, 3];
        let f = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
        let pv = push(f(&positions), 34962);
        let nv = push(f(&normals), 34962);
        let mut ib: Vec<u8> = indices.iter().flat_map(|x| x.to_le_bytes()).collect();
        ib.resize(16, 0);
        let iv = push(ib, 34963);
        let (min, max) = ([c[0] - hw, c[1] - hh, c[2]], [c[0] + hw, c[1] + hh, c[2]]);
        accessors.push(format!(
            r#"{{"bufferView":{pv},"componentType":5126,"count":4,"type":"VEC3","min":{min:?},"max":{max:?}}}"#
        ));
        accessors.push(format!(
            r#"{{"bufferView":{nv},"componentType":5126,"count":4,"type":"VEC3"}}"#
        ));
        accessors.push(format!(
            r#"{{"bufferView":{iv},"componentType":5123,"count":6,"type":"SCALAR"}}"#
        ));
        let a = i * 3;
        meshes.push(format!(
            r#"{{"primitives":[{{"attributes":{{"POSITION":{a},"NORMAL":{}}},"indices":{},"material":{i}}}]}}"#,
            a + 1,
            a + 2
        ));
    }
    let nodes: Vec<String> = quads
        .iter()
        .enumerate()
        .map(|(i, (n, ..))| format!(r#"{{"name":"{n}Node","mesh":{i}}}"#))
        .chain([r#"{"name":"HeadNode","translation":[0,0.5,0]}"#.to_string()])
        .collect();
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":{:?}}}],"nodes":[{}],"meshes":[{}],"materials":[{}],"accessors":[{}],"bufferViews":[{}],"buffers":[{{"byteLength":{}}}]}}"#,
        (0..nodes.len()).collect::<Vec<_>>(),
        nodes.join(","),
        meshes.join(","),
        materials.join(","),
        accessors.join(","),
        views.join(","),
        bin.len()
    );
    let mut json = json.into_bytes();
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}
