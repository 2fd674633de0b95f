//! Meta: who made the avatar and what its licence allows (every field of both versions).

use super::names::VrmEnum;

/// The avatar's description and licence.
#[derive(Debug, Clone, PartialEq)]
pub struct Meta {
    /// Name (1.0 `name`, 0.x `title`).
    pub name: String,
    /// Version of the model (not of VRM).
    pub version: Option<String>,
    /// Authors (1.0 `authors`, 0.x `author` as one entry).
    pub authors: Vec<String>,
    /// Contact information (`contactInformation`).
    pub contact: Option<String>,
    /// References or original works (1.0 `references`, 0.x `reference` as one entry).
    pub references: Vec<String>,
    /// The thumbnail as an index into the glTF images (0.x names a texture; its source).
    pub thumbnail_image: Option<usize>,
    /// The licence and permissions, as the version states them.
    pub licence: Licence,
}

/// The licence fields, per version (they do not map one to one).
#[derive(Debug, Clone, PartialEq)]
pub enum Licence {
    /// VRM 0.x permissions.
    V0(LicenceV0),
    /// VRM 1.0 permissions (VRM Public License).
    V1(LicenceV1),
}

/// VRM 0.x `meta` permissions; `None` where the file leaves a field out.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LicenceV0 {
    /// `allowedUserName`.
    pub allowed_user: Option<AllowedUser>,
    /// `violentUssageName` (sic).
    pub violent_usage: Option<Usage>,
    /// `sexualUssageName` (sic).
    pub sexual_usage: Option<Usage>,
    /// `commercialUssageName` (sic).
    pub commercial_usage: Option<Usage>,
    /// `otherPermissionUrl`.
    pub other_permission_url: Option<String>,
    /// `licenseName`.
    pub license_name: Option<LicenseName>,
    /// `otherLicenseUrl`.
    pub other_license_url: Option<String>,
}

/// VRM 1.0 `meta` licence fields, with the spec's defaults filled in.
#[derive(Debug, Clone, PartialEq)]
pub struct LicenceV1 {
    /// `avatarPermission` (default `onlyAuthor`).
    pub avatar_permission: AvatarPermission,
    /// `allowExcessivelyViolentUsage` (default false).
    pub allow_excessively_violent_usage: bool,
    /// `allowExcessivelySexualUsage` (default false).
    pub allow_excessively_sexual_usage: bool,
    /// `commercialUsage` (default `personalNonProfit`).
    pub commercial_usage: CommercialUsage,
    /// `allowPoliticalOrReligiousUsage` (default false).
    pub allow_political_or_religious_usage: bool,
    /// `allowAntisocialOrHateUsage` (default false).
    pub allow_antisocial_or_hate_usage: bool,
    /// `creditNotation` (default `required`).
    pub credit_notation: CreditNotation,
    /// `allowRedistribution` (default false).
    pub allow_redistribution: bool,
    /// `modification` (default `prohibited`).
    pub modification: Modification,
    /// `licenseUrl` (required).
    pub license_url: String,
    /// `thirdPartyLicenses`.
    pub third_party_licenses: Option<String>,
    /// `otherLicenseUrl`.
    pub other_license_url: Option<String>,
    /// `copyrightInformation`.
    pub copyright_information: Option<String>,
}

/// 0.x `allowedUserName`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AllowedUser {
    /// `OnlyAuthor`.
    OnlyAuthor,
    /// `ExplicitlyLicensedPerson`.
    ExplicitlyLicensedPerson,
    /// `Everyone`.
    Everyone,
}

impl VrmEnum for AllowedUser {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("OnlyAuthor", AllowedUser::OnlyAuthor),
        (
            "ExplicitlyLicensedPerson",
            AllowedUser::ExplicitlyLicensedPerson,
        ),
        ("Everyone", AllowedUser::Everyone),
    ];
}

/// 0.x `Allow` / `Disallow`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Usage {
    /// `Disallow`.
    Disallow,
    /// `Allow`.
    Allow,
}

impl VrmEnum for Usage {
    const NAMES: &'static [(&'static str, Self)] =
        &[("Disallow", Usage::Disallow), ("Allow", Usage::Allow)];
}

/// 0.x `licenseName`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LicenseName {
    /// `Redistribution_Prohibited`.
    RedistributionProhibited,
    /// `CC0`.
    Cc0,
    /// `CC_BY`.
    CcBy,
    /// `CC_BY_NC`.
    CcByNc,
    /// `CC_BY_SA`.
    CcBySa,
    /// `CC_BY_NC_SA`.
    CcByNcSa,
    /// `CC_BY_ND`.
    CcByNd,
    /// `CC_BY_NC_ND`.
    CcByNcNd,
    /// `Other`.
    Other,
}

impl VrmEnum for LicenseName {
    const NAMES: &'static [(&'static str, Self)] = &[
        (
            "Redistribution_Prohibited",
            LicenseName::RedistributionProhibited,
        ),
        ("CC0", LicenseName::Cc0),
        ("CC_BY", LicenseName::CcBy),
        ("CC_BY_NC", LicenseName::CcByNc),
        ("CC_BY_SA", LicenseName::CcBySa),
        ("CC_BY_NC_SA", LicenseName::CcByNcSa),
        ("CC_BY_ND", LicenseName::CcByNd),
        ("CC_BY_NC_ND", LicenseName::CcByNcNd),
        ("Other", LicenseName::Other),
    ];
}

/// 1.0 `avatarPermission`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AvatarPermission {
    /// `onlyAuthor`.
    #[default]
    OnlyAuthor,
    /// `onlySeparatelyLicensedPerson`.
    OnlySeparatelyLicensedPerson,
    /// `everyone`.
    Everyone,
}

impl VrmEnum for AvatarPermission {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("onlyAuthor", AvatarPermission::OnlyAuthor),
        (
            "onlySeparatelyLicensedPerson",
            AvatarPermission::OnlySeparatelyLicensedPerson,
        ),
        ("everyone", AvatarPermission::Everyone),
    ];
}

/// 1.0 `commercialUsage`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CommercialUsage {
    /// `personalNonProfit`.
    #[default]
    PersonalNonProfit,
    /// `personalProfit`.
    PersonalProfit,
    /// `corporation`.
    Corporation,
}

impl VrmEnum for CommercialUsage {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("personalNonProfit", CommercialUsage::PersonalNonProfit),
        ("personalProfit", CommercialUsage::PersonalProfit),
        ("corporation", CommercialUsage::Corporation),
    ];
}

/// 1.0 `creditNotation`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CreditNotation {
    /// `required`.
    #[default]
    Required,
    /// `unnecessary`.
    Unnecessary,
}

impl VrmEnum for CreditNotation {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("required", CreditNotation::Required),
        ("unnecessary", CreditNotation::Unnecessary),
    ];
}

/// 1.0 `modification`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Modification {
    /// `prohibited`.
    #[default]
    Prohibited,
    /// `allowModification`.
    AllowModification,
    /// `allowModificationRedistribution`.
    AllowModificationRedistribution,
}

impl VrmEnum for Modification {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("prohibited", Modification::Prohibited),
        ("allowModification", Modification::AllowModification),
        (
            "allowModificationRedistribution",
            Modification::AllowModificationRedistribution,
        ),
    ];
}
