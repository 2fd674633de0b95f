//! `sumi info`'s VRM part: the avatar (version, meta with every licence field, humanoid,
//! expressions, lookAt, firstPerson), spring bones and node constraints, the extensions not read, and per-material MToon values.

use sumi_gbuffer::scene::{Avatar, Licence, MToonMaterial, Scene, VrmEnum, VrmVersion};

/// Prints the avatar and the extensions the loader did not read.
pub fn print_avatar(scene: &Scene) {
    if let Some(a) = &scene.avatar {
        print(a);
    }
    let springs = &scene.spring_bones;
    if springs.group_count() > 0 || !scene.node_constraints.is_empty() {
        println!(
            "  spring-bone groups {} ({} chains, {} joints, {} colliders), node constraints {}",
            springs.group_count(),
            springs.springs.len(),
            springs.joint_count(),
            springs.colliders.len(),
            scene.node_constraints.len()
        );
    }
    if !scene.ignored_extensions.is_empty() {
        println!("ignored    {}", scene.ignored_extensions.join(", "));
    }
}

fn opt(v: &Option<String>) -> &str {
    v.as_deref().unwrap_or("-")
}

fn name<E: VrmEnum>(v: Option<E>) -> &'static str {
    v.map_or("-", |v| v.vrm_name())
}

fn print(a: &Avatar) {
    match &a.version {
        VrmVersion::V0 { spec_version } => {
            println!("vrm        0.x (specVersion {spec_version:?})")
        }
        VrmVersion::V1 => println!("vrm        1.0"),
    }
    let m = &a.meta;
    println!(
        "  name {:?} version {} authors {:?}",
        m.name,
        opt(&m.version),
        m.authors
    );
    println!(
        "  contact {} references {:?} thumbnail image {}",
        opt(&m.contact),
        m.references,
        m.thumbnail_image.map_or("-".into(), |i| i.to_string())
    );
    match &m.licence {
        Licence::V0(l) => {
            println!(
                "  licence allowedUserName {} violentUssageName {} sexualUssageName {} \
                 commercialUssageName {}",
                name(l.allowed_user),
                name(l.violent_usage),
                name(l.sexual_usage),
                name(l.commercial_usage)
            );
            println!(
                "          licenseName {} otherPermissionUrl {} otherLicenseUrl {}",
                name(l.license_name),
                opt(&l.other_permission_url),
                opt(&l.other_license_url)
            );
        }
        Licence::V1(l) => {
            println!(
                "  licence {} avatarPermission {} commercialUsage {} creditNotation {} \
                 modification {}",
                l.license_url,
                l.avatar_permission.vrm_name(),
                l.commercial_usage.vrm_name(),
                l.credit_notation.vrm_name(),
                l.modification.vrm_name()
            );
            println!(
                "          allowExcessivelyViolentUsage {} allowExcessivelySexualUsage {} \
                 allowPoliticalOrReligiousUsage {} allowAntisocialOrHateUsage {} \
                 allowRedistribution {}",
                l.allow_excessively_violent_usage,
                l.allow_excessively_sexual_usage,
                l.allow_political_or_religious_usage,
                l.allow_antisocial_or_hate_usage,
                l.allow_redistribution
            );
            println!(
                "          copyrightInformation {} thirdPartyLicenses {} otherLicenseUrl {}",
                opt(&l.copyright_information),
                opt(&l.third_party_licenses),
                opt(&l.other_license_url)
            );
        }
    }
    println!(
        "  humanoid {} bones ({} optional bones absent)",
        a.humanoid.bones.len(),
        a.humanoid.missing_optional()
    );
    println!("  expressions {}", a.expressions.len());
    for x in &a.expressions {
        println!(
            "    {:20} {:10} morph {} colour {} uv {}{} blink {} lookAt {} mouth {}",
            x.name,
            x.preset.map_or("custom", |p| p.vrm_name()),
            x.morph_target_binds.len(),
            x.material_color_binds.len(),
            x.texture_transform_binds.len(),
            if x.is_binary { " binary" } else { "" },
            x.override_blink.vrm_name(),
            x.override_look_at.vrm_name(),
            x.override_mouth.vrm_name()
        );
    }
    println!(
        "  lookAt {} offset {:?}",
        a.look_at.kind.vrm_name(),
        a.look_at.offset_from_head_bone.to_array()
    );
    println!(
        "  firstPerson {} annotations",
        a.first_person.annotations.len()
    );
}

/// One material's MToon values as a line, or `None` when it has none.
pub fn mtoon_line(m: Option<&MToonMaterial>) -> Option<String> {
    let t = m?;
    Some(format!(
        "      mtoon {:?} shade {:?} toony {} shift {} giEqualization {} rim {:?} power {} \
         lift {} matcap {:?} outline {:?} width {} colour {:?} uv scroll {:?} rotate {}",
        t.source,
        t.shade_color.to_array(),
        t.shading_toony,
        t.shading_shift,
        t.gi_equalization,
        t.rim_color.to_array(),
        t.rim_fresnel_power,
        t.rim_lift,
        t.matcap_factor.to_array(),
        t.outline_width_mode,
        t.outline_width,
        t.outline_color.to_array(),
        t.uv_scroll_speed.to_array(),
        t.uv_rotation_speed
    ))
}
