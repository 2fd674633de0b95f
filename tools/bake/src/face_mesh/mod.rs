//! The face shadow map baked from the face mesh itself, with no hand-painted masks.
//!
//! # Conventions
//!
//! Those of [`face_map`](crate::face_map): the map value `v` of a texel is the sweep
//! position at which it becomes lit, sweep 0 with the light straight behind the head, 0.5 at
//! its right side (`+R`), 1 straight in front; the map is made for light from the `+R` side
//! and mirrored (`u -> 1 - u`) for the other. The mesh is in head space ([`HeadSpaceMesh`]:
//! `+x = R`, `+y` up, `+z = F`) and its texture coordinates follow glTF: texel row `y = 0`
//! is `v = 0`, the top row of the image.
//!
//! # Method
//!
//! 1. Every triangle is rasterised into UV space at `size x size` (texel centres; exact,
//!    watertight edge rules; a texel covered twice is kept from the first triangle and
//!    counted in [`FaceMeshReport::overlapping_texels`]). Texels outside `0..=1` are skipped:
//!    UVs are neither wrapped nor clamped.
//! 2. At each covered texel the position `p` and the normal are interpolated
//!    barycentrically, and the shading normal is
//!    `n = normalize(lerp(normalize(normal), proxy_normal, proxy_weight))` with
//!    `proxy_normal = normalize((p - c) / r²)`, the [`HeadProxy`] ellipsoid's normal.
//! 3. The texels no triangle covers (the gutter) take the shading normal of the nearest
//!    covered texel (exact Euclidean distance, linear time), so every mask below is filled
//!    from the same source texel and the masks stay consistent.
//! 4. Mask `i` of `steps`, at sweep `s_i = i / (steps - 1)`, is lit where `dot(n, L) > 0`
//!    with `L = (sin(pi s_i), 0, -cos(pi s_i))`, the direction towards the light.
//! 5. The masks go through [`bake_face_map`] (size unchanged, `blur_sigma` passed on), and
//!    the gutter of the baked map is filled again from the same sources, so each gutter
//!    texel holds exactly its nearest covered texel's value and bilinear sampling across UV
//!    seams and island edges does not bleed.
//!
//! The baked value follows [`analytic_threshold`] of the shading normal to within about one
//! step of the sweep (`1 / (steps - 1)`).

mod options;
mod shading;

pub use crate::head_mesh::{HeadProxy, HeadSpaceMesh};
pub use options::{FaceMeshOptions, MAX_MASK_TEXELS, MAX_SIZE, MAX_STEPS};
pub use shading::analytic_threshold;

use glam::DVec3;

use crate::face_map::{bake_face_map, FaceMap, FaceMapOptions};
use crate::gutter::Gutter;
use crate::head_mesh::check_mesh;
use crate::mask::Mask;
use crate::uv_raster::{rasterise, Raster};
use crate::BakeError;
use shading::{light_direction, shading_normal};

/// The mesh's name in error messages.
const FACE: &str = "face mesh";

/// What [`bake_face_from_mesh`] noticed about the mesh's UV layout.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaceMeshReport {
    /// Texels covered by at least one triangle.
    pub covered_texels: usize,
    /// Texels covered by two triangles or more: overlapping or mirrored UVs, whose texels
    /// can hold only one of the triangles' values (the first one's, in index order).
    pub overlapping_texels: usize,
    /// Triangles with no area in UV space, which cover nothing.
    pub degenerate_triangles: usize,
    /// The fraction of the covered texels whose mirror image (`u -> 1 - u`, the texel
    /// `(size - 1 - x, y)`) is not covered. The map is mirrored for light from the `-R`
    /// side, which assumes a UV layout symmetric about `u = 0.5`: 0 for such a layout, near
    /// 1 for a layout of one half of the face only.
    pub asymmetry: f32,
}

/// The result of [`bake_face_from_mesh`].
#[derive(Clone, Debug, PartialEq)]
pub struct FaceMeshBake {
    /// The face shadow map, `size x size`; its `report` counts the texels whose shading
    /// normal faces backwards (lit at the start of the sweep, then dark again).
    pub map: FaceMap,
    /// The lit masks the map was baked from, `steps` of them, gutter filled.
    pub masks: Vec<Mask>,
    /// The texels covered by a triangle (lit), the rest being the gutter.
    pub coverage: Mask,
    /// What the baker noticed about the mesh.
    pub report: FaceMeshReport,
}

/// Bakes the face shadow map of `mesh`, with the light sweeping round `proxy`, the head.
/// See the [module docs](self) for the method.
///
/// Errors ([`BakeError::Mesh`] or [`BakeError::InvalidOptions`], naming the field): normals
/// or uvs not one per position, an index count that is not a multiple of 3, an index out of
/// range, a number that is not finite, a uv beyond `±65536`, a proxy radius that is not
/// finite and `> 0`, an option out of range, or a mesh that covers no texel of the unit UV
/// square (no triangles, or all outside it, or all degenerate).
pub fn bake_face_from_mesh(
    mesh: &HeadSpaceMesh,
    proxy: &HeadProxy,
    opts: &FaceMeshOptions,
) -> Result<FaceMeshBake, BakeError> {
    opts.check()?;
    check_mesh(mesh, FACE)?;
    proxy.check()?;
    let size = opts.size;
    let weight = f64::from(opts.proxy_weight);
    let Raster {
        texels,
        covered,
        overlapping,
        degenerate,
    } = rasterise(&mesh.uvs, &mesh.indices, size, |hit| {
        let p = hit.interpolate(&mesh.positions);
        let n = hit.interpolate(&mesh.normals);
        shading_normal(n, proxy.normal_at_f64(p), weight)
    });
    let lit = texels.iter().map(Option::is_some).collect();
    let coverage = Mask::new(size, size, lit, "face mesh coverage")?;
    let gutter = Gutter::new(&coverage).ok_or_else(|| no_texel(mesh, size))?;

    let mut normals: Vec<DVec3> = texels
        .into_iter()
        .map(|n| n.unwrap_or(DVec3::ZERO))
        .collect();
    gutter.fill(&mut normals);
    let last = f64::from(opts.steps - 1);
    let masks = (0..opts.steps)
        .map(|i| {
            let sweep = f64::from(i) / last;
            let light = light_direction(sweep);
            let lit = normals.iter().map(|n| n.dot(light) > 0.0).collect();
            Mask::new(
                size,
                size,
                lit,
                format!("face mesh mask {i} (sweep {sweep:.4})"),
            )
        })
        .collect::<Result<Vec<_>, _>>()?;

    let mut map = bake_face_map(
        &masks,
        &FaceMapOptions {
            size: None,
            blur_sigma: opts.blur_sigma,
            sweep_positions: None,
        },
    )?;
    gutter.fill(&mut map.values);

    let report = FaceMeshReport {
        covered_texels: covered,
        overlapping_texels: overlapping,
        degenerate_triangles: degenerate,
        asymmetry: asymmetry(&coverage),
    };
    Ok(FaceMeshBake {
        map,
        masks,
        coverage,
        report,
    })
}

fn no_texel(mesh: &HeadSpaceMesh, size: u32) -> BakeError {
    BakeError::mesh(
        FACE,
        format!(
            "covers no texel of the {size}x{size} map ({} triangles; \
             are its uvs inside 0..1?)",
            mesh.indices.len() / 3
        ),
    )
}

/// The fraction of the covered texels whose mirror `(width - 1 - x, y)` is not covered; 0
/// when none is covered.
fn asymmetry(coverage: &Mask) -> f32 {
    let width = coverage.width() as usize;
    let lit = coverage.lit();
    let (mut covered, mut lonely) = (0usize, 0usize);
    for row in lit.chunks_exact(width.max(1)) {
        for (x, &c) in row.iter().enumerate() {
            if c {
                covered += 1;
                lonely += usize::from(!row[width - 1 - x]);
            }
        }
    }
    if covered == 0 {
        0.0
    } else {
        (lonely as f64 / covered as f64) as f32
    }
}
