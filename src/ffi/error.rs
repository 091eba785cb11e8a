//! What a C call reports: `hall_status`, the optional `hall_error` with its detail, and the
//! names of the codes (`hall_status_str`, `hall_detail_str`, `hall_ray_kind_str`).

use super::{guard, out_arg};
use crate::error::{Problem, RayKind, TraceError};
use core::ffi::{CStr, c_char};

/// What a fallible entry point reports. `HALL_STATUS_OK` is 0; every other value is a failure
/// and means no output was written (except where a batch entry point says otherwise).
/// [`hall_status_str`] names every code.
#[repr(u32)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum hall_status {
    /// Success.
    #[default]
    Ok = 0,
    /// A required pointer was NULL.
    NullArgument = 1,
    /// An argument was out of range: NaN or infinite where a finite value is needed, a zero
    /// vector, an index of refraction ≤ 0, an unknown enum value, a count that does not fit, or
    /// a misaligned pointer.
    InvalidArgument = 2,
    /// A material failed validation (negative or non-finite coefficient or color, negative
    /// exponent, index not positive and finite, unknown enum value).
    InvalidMaterial = 3,
    /// A scene callback returned an unusable hit: NaN or non-positive distance, a non-finite
    /// point, a negative or non-finite error bound, a zero or non-finite normal, a material index
    /// past the table, or a return value other than 0, 1 or negative (an occlusion callback: other
    /// than 0 or negative); or an unusable color: a
    /// NaN, infinite or negative shadow transmittance or background radiance.
    InvalidHit = 4,
    /// A scene callback reported failure (returned a negative value).
    CallbackFailed = 5,
    /// hall panicked internally (a bug in hall); the call had no effect.
    Panic = 6,
    /// A batch was valid and traced, and every result was written, but at least one ray
    /// failed: each result's `status` and `detail` say which and why. (The other failure
    /// statuses from a batch mean the call was rejected and nothing was written.)
    RaysFailed = 7,
}

/// Which check failed, as a `hall_error` and a failed batch result report it (`detail`,
/// `uint32_t` in C; 0 is "no detail"): the checks the Rust API shares (its `Problem`, with the
/// same names) and the C layer's own (struct sizes, reserved fields, counts, enum values, hit
/// flags, callback results). The numbers are the ABI's: a code is never reused for another
/// meaning, and later versions only add codes. `hall_detail_str` describes each.
#[repr(u32)]
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum hall_detail {
    /// Settings: ε is negative, NaN or infinite.
    Epsilon = 1,
    /// Settings: a fixed offset is negative, NaN, or beyond 1e30.
    FixedOffset = 2,
    /// Settings: the outside medium's index is not positive and finite.
    OutsideIndex = 3,
    /// Settings: the outside medium's attenuation has a negative or non-finite channel.
    OutsideAttenuation = 4,
    /// Settings: an enum-valued field holds a value outside its enum.
    SettingsValue = 5,
    /// A struct's `size` field is neither 0 (where that means the defaults) nor the size this
    /// library knows: the host was built against another version of `hall.h`.
    StructSize = 6,
    /// A `reserved` field is not 0.
    Reserved = 7,
    /// A count does not fit: a batch of more than `UINT32_MAX` rays, a table of more than
    /// `UINT32_MAX` materials, an array whose bytes exceed the address space.
    Count = 8,
    /// Settings: the number of wavelength bands is above `HALL_MAX_BANDS`.
    Bands = 9,
    /// A primary ray's origin is not finite, or a coordinate is beyond 1e30.
    RayOrigin = 10,
    /// A primary ray's direction is zero or not finite.
    RayDirection = 11,
    /// Settings: `light_epsilon` is negative, NaN or infinite.
    LightEpsilon = 12,
    /// A struct's `size` is 0, which means the defaults only when every other byte is 0, and
    /// another field is set: set `size` to `sizeof` the struct (`hall_settings_init` does).
    SizeNotSet = 13,
    /// Settings: `outside_ior` is 0, which no medium has and which a zeroed struct holds: fill
    /// the struct with `hall_settings_init`, then set the fields to change.
    SettingsNotInitialized = 14,
    /// A pointer is not aligned for the type it points to (`field` names it when it is a
    /// struct's field). hall cannot tell a dangling or garbage pointer from a good one; this is
    /// the part of that it can check.
    Misaligned = 15,
    /// Settings: `error_budget` is negative, NaN or infinite.
    ErrorBudget = 16,
    /// A material coefficient (ksr, kst, kdr) is negative or not finite.
    MaterialCoefficient = 20,
    /// A material color has a negative or non-finite channel.
    MaterialColor = 21,
    /// A material exponent is negative or NaN.
    MaterialExponent = 22,
    /// A material's refractive index (or a conductor's) is not positive and finite.
    MaterialIndex = 23,
    /// A material field (or a `hall_dispersion`'s kind or unused coefficient) holds a value
    /// outside its enum.
    MaterialValue = 24,
    /// A Schlick F0 has a channel above 1.
    MaterialReflectance = 25,
    /// A material's dispersion model is unusable.
    MaterialDispersion = 26,
    /// A light's position is not finite, or a coordinate is beyond 1e30.
    LightPosition = 30,
    /// A directional light's direction is zero or not finite.
    LightDirection = 31,
    /// A light's intensity has a negative or non-finite channel.
    LightIntensity = 32,
    /// A light field holds a value outside its enum.
    LightValue = 33,
    /// The scene's ambient light has a negative or non-finite channel.
    Ambient = 40,
    /// The background radiance has a negative or non-finite channel.
    Background = 41,
    /// An occlusion query returned a negative or non-finite transmittance.
    Transmittance = 42,
    /// A hit's distance is NaN, zero, negative or infinite.
    HitDistance = 50,
    /// A hit's distance is beyond the ray's `t_max`.
    HitBeyondTMax = 51,
    /// A hit point is not finite, or a coordinate is beyond 1e30.
    HitPoint = 52,
    /// A hit's error bound is negative, NaN or absurd for the point.
    HitErrorBound = 53,
    /// A hit's geometric normal is zero or not finite.
    GeometricNormal = 54,
    /// A hit's shading normal is zero or not finite.
    ShadingNormal = 55,
    /// A hit names a material past the end of the table.
    MaterialId = 56,
    /// A hit's diffuse override has a negative or non-finite channel.
    DiffuseOverride = 57,
    /// A hit's `flags` has a bit set that this library does not know.
    HitFlags = 58,
    /// A scene callback returned a value outside its contract.
    CallbackResult = 60,
    /// An intersection helper's shape: a sphere's centre, a plane's point or a triangle's
    /// vertex is not finite or beyond 1e30.
    ShapePoint = 70,
    /// An intersection helper's sphere: the radius is not positive and finite, or reaches
    /// beyond 1e30 from its centre.
    ShapeRadius = 71,
    /// An intersection helper's plane: the normal is zero or not finite.
    ShapeNormal = 72,
    /// An intersection helper's ray: `t_max` is NaN.
    RayTMax = 73,
}

c_enum!(hall_detail {
    Epsilon,
    FixedOffset,
    OutsideIndex,
    OutsideAttenuation,
    SettingsValue,
    StructSize,
    Reserved,
    Count,
    Bands,
    RayOrigin,
    RayDirection,
    LightEpsilon,
    SizeNotSet,
    SettingsNotInitialized,
    Misaligned,
    ErrorBudget,
    MaterialCoefficient,
    MaterialColor,
    MaterialExponent,
    MaterialIndex,
    MaterialValue,
    MaterialReflectance,
    MaterialDispersion,
    LightPosition,
    LightDirection,
    LightIntensity,
    LightValue,
    Ambient,
    Background,
    Transmittance,
    HitDistance,
    HitBeyondTMax,
    HitPoint,
    HitErrorBound,
    GeometricNormal,
    ShadingNormal,
    MaterialId,
    DiffuseOverride,
    HitFlags,
    CallbackResult,
    ShapePoint,
    ShapeRadius,
    ShapeNormal,
    RayTMax,
});

impl From<Problem> for hall_detail {
    fn from(p: Problem) -> Self {
        match p {
            Problem::Epsilon => hall_detail::Epsilon,
            Problem::FixedOffset => hall_detail::FixedOffset,
            Problem::OutsideIndex => hall_detail::OutsideIndex,
            Problem::OutsideAttenuation => hall_detail::OutsideAttenuation,
            Problem::Bands => hall_detail::Bands,
            Problem::RayOrigin => hall_detail::RayOrigin,
            Problem::RayDirection => hall_detail::RayDirection,
            Problem::LightEpsilon => hall_detail::LightEpsilon,
            Problem::ErrorBudget => hall_detail::ErrorBudget,
            Problem::MaterialCoefficient => hall_detail::MaterialCoefficient,
            Problem::MaterialColor => hall_detail::MaterialColor,
            Problem::MaterialExponent => hall_detail::MaterialExponent,
            Problem::MaterialIndex => hall_detail::MaterialIndex,
            Problem::MaterialReflectance => hall_detail::MaterialReflectance,
            Problem::MaterialDispersion => hall_detail::MaterialDispersion,
            Problem::LightPosition => hall_detail::LightPosition,
            Problem::LightDirection => hall_detail::LightDirection,
            Problem::LightIntensity => hall_detail::LightIntensity,
            Problem::Ambient => hall_detail::Ambient,
            Problem::Background => hall_detail::Background,
            Problem::Transmittance => hall_detail::Transmittance,
            Problem::HitDistance => hall_detail::HitDistance,
            Problem::HitBeyondTMax => hall_detail::HitBeyondTMax,
            Problem::HitPoint => hall_detail::HitPoint,
            Problem::HitErrorBound => hall_detail::HitErrorBound,
            Problem::GeometricNormal => hall_detail::GeometricNormal,
            Problem::ShadingNormal => hall_detail::ShadingNormal,
            Problem::MaterialId { .. } => hall_detail::MaterialId,
            Problem::DiffuseOverride => hall_detail::DiffuseOverride,
            Problem::ShapePoint => hall_detail::ShapePoint,
            Problem::ShapeRadius => hall_detail::ShapeRadius,
            Problem::ShapeNormal => hall_detail::ShapeNormal,
            Problem::RayTMax => hall_detail::RayTMax,
        }
    }
}

impl hall_detail {
    /// Returns the code (the C value of `detail`).
    #[inline]
    #[must_use]
    pub const fn code(self) -> u32 {
        self as u32
    }

    /// Returns the detail with code `code`; `None` for 0 ("no detail") and unknown codes.
    #[must_use]
    pub fn from_code(code: u32) -> Option<Self> {
        Self::try_from(code).ok()
    }

    /// Returns the Rust API's [`Problem`] for this code, `None` for the checks only the C
    /// layer makes (the fields of [`Problem::MaterialId`] are 0 here: a `hall_error` carries
    /// them).
    #[must_use]
    pub fn problem(self) -> Option<Problem> {
        Problem::ALL
            .iter()
            .copied()
            .find(|&p| hall_detail::from(p) == self)
    }

    /// Returns a short description, as `hall_detail_str` gives it (the [`Problem`]'s own for a
    /// code the Rust API shares).
    #[must_use]
    pub fn description(self) -> &'static str {
        self.c_description().to_str().unwrap_or("")
    }

    /// [`hall_detail::description`], NUL-terminated.
    #[must_use]
    pub fn c_description(self) -> &'static CStr {
        match self {
            hall_detail::SettingsValue => c"a settings field is outside its enum",
            hall_detail::StructSize => {
                c"a struct's size field does not match this library's hall.h"
            }
            hall_detail::Reserved => c"a reserved field is not zero",
            hall_detail::Count => c"a count or table size does not fit in 32 bits",
            hall_detail::MaterialValue => c"a material field is outside its enum",
            hall_detail::LightValue => c"a light field is outside its enum",
            hall_detail::HitFlags => c"a hit's flags have an unknown bit set",
            hall_detail::CallbackResult => {
                c"a scene callback returned a value outside its contract"
            }
            hall_detail::SizeNotSet => {
                c"a struct's size is 0 but other fields are set: set size to sizeof the struct, or fill it with hall_settings_init"
            }
            hall_detail::SettingsNotInitialized => {
                c"hall_settings.outside_ior is 0, as in a zeroed struct: fill the settings with hall_settings_init, then set the fields to change"
            }
            hall_detail::Misaligned => c"a pointer is not aligned for its type",
            shared => shared.problem().map_or(c"", Problem::c_description),
        }
    }
}

impl core::fmt::Display for hall_detail {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.description())
    }
}

/// Which field of which struct a check is about (`hall_error.field`, `uint32_t` in C; 0 is
/// none): for the checks whose detail alone does not say, an enum value (`HALL_DETAIL_*_VALUE`),
/// a reserved field, a `size`, a pointer that is NULL with a count or misaligned, a table's
/// count, and a hit's material index. `hall_field_str` names each ("hall_settings.bottom").
#[repr(u32)]
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum hall_field {
    /// `hall_settings.size`.
    SettingsSize = 1,
    /// `hall_settings.offset`.
    SettingsOffset = 2,
    /// `hall_settings.bottom`.
    SettingsBottom = 3,
    /// `hall_settings.shader`.
    SettingsShader = 4,
    /// `hall_settings.outside_ior`.
    SettingsOutsideIor = 5,
    /// `hall_settings.outside_attenuation.kind`.
    SettingsOutsideAttenuationKind = 6,
    /// `hall_settings.error_unit`.
    SettingsErrorUnit = 7,
    /// `hall_material.fsr.kind`.
    MaterialFsrKind = 20,
    /// `hall_material.fst.kind`.
    MaterialFstKind = 21,
    /// `hall_material.tr.kind`.
    MaterialTrKind = 22,
    /// `hall_material.tt.kind`.
    MaterialTtKind = 23,
    /// `hall_material.specular_lobe`.
    MaterialSpecularLobe = 24,
    /// `hall_material.transmission_lobe`.
    MaterialTransmissionLobe = 25,
    /// `hall_dispersion.kind`.
    DispersionKind = 30,
    /// `hall_dispersion.coefficients` (one the kind does not use is not 0).
    DispersionCoefficients = 31,
    /// `hall_dispersion.convention` (not a `hall_index_convention`, or set for NONE).
    DispersionConvention = 32,
    /// `hall_light.kind`.
    LightKind = 40,
    /// `hall_light.falloff`.
    LightFalloff = 41,
    /// `hall_scene_desc.size`.
    SceneDescSize = 50,
    /// `hall_scene_desc.reserved`.
    SceneDescReserved = 51,
    /// `hall_scene_desc.intersect`.
    SceneDescIntersect = 52,
    /// `hall_scene_desc.materials`.
    SceneDescMaterials = 53,
    /// `hall_scene_desc.material_count`.
    SceneDescMaterialCount = 54,
    /// `hall_scene_desc.lights`.
    SceneDescLights = 55,
    /// `hall_scene_desc.dispersions`.
    SceneDescDispersions = 56,
    /// `hall_hit.flags`.
    HitFlags = 60,
    /// `hall_hit.reserved`.
    HitReserved = 61,
    /// `hall_hit.material`.
    HitMaterial = 62,
}

c_enum!(hall_field {
    SettingsSize,
    SettingsOffset,
    SettingsBottom,
    SettingsShader,
    SettingsOutsideIor,
    SettingsOutsideAttenuationKind,
    SettingsErrorUnit,
    MaterialFsrKind,
    MaterialFstKind,
    MaterialTrKind,
    MaterialTtKind,
    MaterialSpecularLobe,
    MaterialTransmissionLobe,
    DispersionKind,
    DispersionCoefficients,
    DispersionConvention,
    LightKind,
    LightFalloff,
    SceneDescSize,
    SceneDescReserved,
    SceneDescIntersect,
    SceneDescMaterials,
    SceneDescMaterialCount,
    SceneDescLights,
    SceneDescDispersions,
    HitFlags,
    HitReserved,
    HitMaterial,
});

impl hall_field {
    /// The field's name as C writes it, as `hall_field_str` gives it.
    #[must_use]
    pub const fn c_name(self) -> &'static CStr {
        match self {
            hall_field::SettingsSize => c"hall_settings.size",
            hall_field::SettingsOffset => c"hall_settings.offset",
            hall_field::SettingsBottom => c"hall_settings.bottom",
            hall_field::SettingsShader => c"hall_settings.shader",
            hall_field::SettingsOutsideIor => c"hall_settings.outside_ior",
            hall_field::SettingsOutsideAttenuationKind => c"hall_settings.outside_attenuation.kind",
            hall_field::SettingsErrorUnit => c"hall_settings.error_unit",
            hall_field::MaterialFsrKind => c"hall_material.fsr.kind",
            hall_field::MaterialFstKind => c"hall_material.fst.kind",
            hall_field::MaterialTrKind => c"hall_material.tr.kind",
            hall_field::MaterialTtKind => c"hall_material.tt.kind",
            hall_field::MaterialSpecularLobe => c"hall_material.specular_lobe",
            hall_field::MaterialTransmissionLobe => c"hall_material.transmission_lobe",
            hall_field::DispersionKind => c"hall_dispersion.kind",
            hall_field::DispersionCoefficients => c"hall_dispersion.coefficients",
            hall_field::DispersionConvention => c"hall_dispersion.convention",
            hall_field::LightKind => c"hall_light.kind",
            hall_field::LightFalloff => c"hall_light.falloff",
            hall_field::SceneDescSize => c"hall_scene_desc.size",
            hall_field::SceneDescReserved => c"hall_scene_desc.reserved",
            hall_field::SceneDescIntersect => c"hall_scene_desc.intersect",
            hall_field::SceneDescMaterials => c"hall_scene_desc.materials",
            hall_field::SceneDescMaterialCount => c"hall_scene_desc.material_count",
            hall_field::SceneDescLights => c"hall_scene_desc.lights",
            hall_field::SceneDescDispersions => c"hall_scene_desc.dispersions",
            hall_field::HitFlags => c"hall_hit.flags",
            hall_field::HitReserved => c"hall_hit.reserved",
            hall_field::HitMaterial => c"hall_hit.material",
        }
    }
}

/// Returns a static, NUL-terminated name for a `hall_field` value ("hall_settings.bottom"); 0
/// gives "no field", unknown values "unknown field". Never NULL.
#[unsafe(no_mangle)]
pub extern "C" fn hall_field_str(field: u32) -> *const c_char {
    if field == 0 {
        return c"no field".as_ptr();
    }
    hall_field::try_from(field)
        .map_or(c"unknown field", hall_field::c_name)
        .as_ptr()
}

/// What went wrong, in detail, for the entry points that take a `hall_error *` (which may be
/// NULL). Written on every return, success included (then all zero but `index`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct hall_error {
    /// The status the call returned; for a batch that returned `HALL_STATUS_RAYS_FAILED`, the
    /// first failed ray's own status (`HALL_STATUS_INVALID_HIT`, `HALL_STATUS_CALLBACK_FAILED`,
    /// …).
    pub status: hall_status,
    /// A `hall_detail` value: which check failed (0: no detail, as for a NULL pointer or a
    /// callback that reported failure). `hall_detail_str` names it.
    pub detail: u32,
    /// A `hall_ray_kind` value: the kind of the ray whose answer failed the check (meaningful
    /// for `HALL_STATUS_INVALID_HIT` and `HALL_STATUS_CALLBACK_FAILED`; 0 otherwise, which is
    /// also `HALL_RAY_KIND_PRIMARY`: read it with the status). `hall_ray_kind_str` names it.
    pub ray_kind: u32,
    /// That ray's depth (the primary ray is 0).
    pub depth: u32,
    /// The index of the offending entry: the material or light in the table given to
    /// `hall_scene_new`, or the first failed ray in a batch; `UINT64_MAX` when none applies.
    pub index: u64,
    /// A `hall_field` value: the field the check is about, where the detail alone does not say
    /// (an enum field, a reserved field, a `size`, a table pointer or count, a hit's material);
    /// 0 otherwise. `hall_field_str` names it.
    pub field: u32,
    /// With `HALL_DETAIL_MATERIAL_ID`: the material index the hit named (0 otherwise).
    pub material: u32,
    /// With `HALL_DETAIL_MATERIAL_ID`: the number of materials in the scene's table (0
    /// otherwise).
    pub material_count: u32,
    /// Zero.
    pub reserved: u32,
}

impl Default for hall_error {
    fn default() -> Self {
        hall_error {
            status: hall_status::Ok,
            detail: 0,
            ray_kind: 0,
            depth: 0,
            index: u64::MAX,
            field: 0,
            material: 0,
            material_count: 0,
            reserved: 0,
        }
    }
}

/// A failure inside the C layer, on its way to a `hall_status` and a `hall_error`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Fail {
    pub(crate) status: hall_status,
    pub(crate) detail: Option<hall_detail>,
    pub(crate) kind: RayKind,
    pub(crate) depth: u32,
    pub(crate) index: Option<u64>,
    pub(crate) field: Option<hall_field>,
    /// [`Problem::MaterialId`]'s index and table size.
    pub(crate) material: Option<(u32, u32)>,
}

impl Fail {
    pub(crate) fn new(status: hall_status, detail: impl Into<hall_detail>) -> Self {
        Fail {
            detail: Some(detail.into()),
            ..Fail::from(status)
        }
    }
    /// The same failure, about `field`.
    pub(crate) const fn field(self, field: hall_field) -> Self {
        Fail {
            field: Some(field),
            ..self
        }
    }
    pub(crate) fn arg(detail: impl Into<hall_detail>) -> Self {
        Self::new(hall_status::InvalidArgument, detail)
    }
    pub(crate) const fn at(self, index: usize) -> Self {
        Fail {
            index: Some(index as u64),
            ..self
        }
    }
    pub(crate) fn error(&self) -> hall_error {
        hall_error {
            status: self.status,
            detail: self.detail.map_or(0, hall_detail::code),
            ray_kind: self.kind as u32,
            depth: self.depth,
            index: self.index.unwrap_or(u64::MAX),
            field: self.field.map_or(0, |f| f as u32),
            material: self.material.map_or(0, |m| m.0),
            material_count: self.material.map_or(0, |m| m.1),
            reserved: 0,
        }
    }
}

impl From<hall_status> for Fail {
    fn from(status: hall_status) -> Self {
        Fail {
            status,
            detail: None,
            kind: RayKind::Primary,
            depth: 0,
            index: None,
            field: None,
            material: None,
        }
    }
}

impl From<Fail> for hall_status {
    fn from(f: Fail) -> Self {
        f.status
    }
}

impl From<TraceError> for Fail {
    fn from(e: TraceError) -> Self {
        match e {
            TraceError::InvalidSettings(p)
            | TraceError::InvalidRay(p)
            | TraceError::InvalidScene(p) => Fail::arg(p),
            TraceError::InvalidHit {
                problem,
                kind,
                depth,
            } => {
                let fail = Fail {
                    kind,
                    depth,
                    ..Fail::new(hall_status::InvalidHit, problem)
                };
                match problem {
                    Problem::MaterialId { index, count } => Fail {
                        material: Some((index, count)),
                        ..fail.field(hall_field::HitMaterial)
                    },
                    _ => fail,
                }
            }
        }
    }
}

/// Writes `e` to `*out` when `out` is not NULL (and aligned).
///
/// # Safety
/// A non-null `out` must be valid for writes.
#[inline]
pub(crate) unsafe fn report(out: *mut hall_error, e: hall_error) {
    if !out.is_null() && out.is_aligned() {
        // SAFETY: the caller's contract.
        unsafe { out.write(e) };
    }
}

/// Runs `f`, writes its outcome to `*error` (when not NULL) and returns its status.
///
/// # Safety
/// As [`report`].
#[inline]
pub(crate) unsafe fn reporting(
    error: *mut hall_error,
    f: impl FnOnce() -> Result<hall_status, Fail>,
) -> hall_status {
    let e = match f() {
        Ok(status) => hall_error {
            status,
            ..hall_error::default()
        },
        Err(fail) => fail.error(),
    };
    // SAFETY: the caller's contract.
    unsafe { report(error, e) };
    e.status
}

/// The body of every entry point with one output: runs `f` inside the panic guard and writes
/// its value to `*out` **only when it succeeds**. `out` is checked first (NULL is
/// `HALL_STATUS_NULL_ARGUMENT`, misaligned `HALL_STATUS_INVALID_ARGUMENT`); `*error`, when not
/// NULL, gets the outcome as [`reporting`] writes it (pass NULL for the entry points without
/// one). An internal panic returns [`hall_status::Panic`] and writes nothing.
///
/// # Safety
/// A non-null, aligned `out` must be valid for writes of a `T`; `error` as [`report`].
#[inline]
pub(crate) unsafe fn output<T>(
    out: *mut T,
    error: *mut hall_error,
    f: impl FnOnce() -> Result<T, Fail>,
) -> hall_status {
    guard(hall_status::Panic, || {
        // SAFETY: the caller's contract.
        unsafe {
            reporting(error, || {
                out_arg(out)?;
                let value = f()?;
                // SAFETY: checked non-null and aligned; writable by the caller's contract.
                out.write(value);
                Ok(hall_status::Ok)
            })
        }
    })
}

/// Returns a static, NUL-terminated English description of a `hall_detail` code. Never NULL:
/// 0 gives "no detail", unknown codes "unknown detail". Owned by hall, valid for the life of
/// the program.
#[unsafe(no_mangle)]
pub extern "C" fn hall_detail_str(detail: u32) -> *const c_char {
    guard(c"unknown detail".as_ptr(), || {
        if detail == 0 {
            return c"no detail".as_ptr();
        }
        hall_detail::from_code(detail)
            .map_or(c"unknown detail", hall_detail::c_description)
            .as_ptr()
    })
}

c_enum!(RayKind {
    Primary,
    Reflection,
    Transmission,
    Shadow
});

/// Returns a static, NUL-terminated name for a `hall_ray_kind` value ("primary", "reflected",
/// "transmitted", "shadow"); "unknown ray kind" otherwise. Never NULL.
#[unsafe(no_mangle)]
pub extern "C" fn hall_ray_kind_str(kind: u32) -> *const c_char {
    RayKind::try_from(kind)
        .map_or(c"unknown ray kind", RayKind::c_name)
        .as_ptr()
}

/// Returns a static, NUL-terminated English name for a status code. Never NULL: unknown codes
/// give "unknown status". The string is owned by hall and valid for the life of the program.
#[unsafe(no_mangle)]
pub extern "C" fn hall_status_str(status: u32) -> *const c_char {
    hall_status::try_from(status)
        .map_or(c"unknown status", hall_status::c_name)
        .as_ptr()
}

c_enum!(hall_status {
    Ok,
    NullArgument,
    InvalidArgument,
    InvalidMaterial,
    InvalidHit,
    CallbackFailed,
    Panic,
    RaysFailed
});

impl hall_status {
    /// The status's name, as `hall_status_str` gives it.
    const fn c_name(self) -> &'static CStr {
        match self {
            hall_status::Ok => c"ok",
            hall_status::NullArgument => c"null argument",
            hall_status::InvalidArgument => c"invalid argument",
            hall_status::InvalidMaterial => c"invalid material",
            hall_status::InvalidHit => c"invalid hit from a scene callback",
            hall_status::CallbackFailed => c"scene callback failed",
            hall_status::Panic => c"internal panic",
            hall_status::RaysFailed => c"some rays of the batch failed",
        }
    }
}

// The layouts C sees; tests/c/bad_input.c and examples/c/host.cpp assert the same numbers.
const _: () = {
    assert!(size_of::<hall_status>() == 4);
    assert!(size_of::<hall_error>() == 40 && align_of::<hall_error>() == 8);
};

#[cfg(test)]
mod tests {
    use super::*;

    /// Every `hall_detail` code, by number: the ABI's values, which no change may move.
    const CODES: [(hall_detail, u32); 44] = [
        (hall_detail::Epsilon, 1),
        (hall_detail::FixedOffset, 2),
        (hall_detail::OutsideIndex, 3),
        (hall_detail::OutsideAttenuation, 4),
        (hall_detail::SettingsValue, 5),
        (hall_detail::StructSize, 6),
        (hall_detail::Reserved, 7),
        (hall_detail::Count, 8),
        (hall_detail::Bands, 9),
        (hall_detail::RayOrigin, 10),
        (hall_detail::RayDirection, 11),
        (hall_detail::LightEpsilon, 12),
        (hall_detail::SizeNotSet, 13),
        (hall_detail::SettingsNotInitialized, 14),
        (hall_detail::Misaligned, 15),
        (hall_detail::ErrorBudget, 16),
        (hall_detail::MaterialCoefficient, 20),
        (hall_detail::MaterialColor, 21),
        (hall_detail::MaterialExponent, 22),
        (hall_detail::MaterialIndex, 23),
        (hall_detail::MaterialValue, 24),
        (hall_detail::MaterialReflectance, 25),
        (hall_detail::MaterialDispersion, 26),
        (hall_detail::LightPosition, 30),
        (hall_detail::LightDirection, 31),
        (hall_detail::LightIntensity, 32),
        (hall_detail::LightValue, 33),
        (hall_detail::Ambient, 40),
        (hall_detail::Background, 41),
        (hall_detail::Transmittance, 42),
        (hall_detail::HitDistance, 50),
        (hall_detail::HitBeyondTMax, 51),
        (hall_detail::HitPoint, 52),
        (hall_detail::HitErrorBound, 53),
        (hall_detail::GeometricNormal, 54),
        (hall_detail::ShadingNormal, 55),
        (hall_detail::MaterialId, 56),
        (hall_detail::DiffuseOverride, 57),
        (hall_detail::HitFlags, 58),
        (hall_detail::CallbackResult, 60),
        (hall_detail::ShapePoint, 70),
        (hall_detail::ShapeRadius, 71),
        (hall_detail::ShapeNormal, 72),
        (hall_detail::RayTMax, 73),
    ];

    /// The C-only checks: the codes no Rust `Problem` has.
    const C_ONLY: [hall_detail; 11] = [
        hall_detail::SettingsValue,
        hall_detail::StructSize,
        hall_detail::Reserved,
        hall_detail::Count,
        hall_detail::MaterialValue,
        hall_detail::LightValue,
        hall_detail::HitFlags,
        hall_detail::CallbackResult,
        hall_detail::SizeNotSet,
        hall_detail::SettingsNotInitialized,
        hall_detail::Misaligned,
    ];

    #[test]
    fn detail_codes_keep_their_numbers() {
        for (d, code) in CODES {
            assert_eq!(d.code(), code, "{d:?}");
            assert_eq!(hall_detail::from_code(code), Some(d));
        }
        // No other code is known: 0 is "no detail", and the gaps are unused.
        let known = (0..=1000)
            .filter(|&c| hall_detail::from_code(c).is_some())
            .count();
        assert_eq!(known, CODES.len());
        assert_eq!(hall_detail::from_code(0), None);
    }

    /// `From<Problem>` is one-to-one onto the codes that are not C-only, `problem` is its
    /// inverse, and a shared code has its `Problem`'s description.
    #[test]
    fn problems_map_one_to_one_onto_the_shared_codes() {
        let mut seen = std::collections::HashSet::new();
        for &p in Problem::ALL {
            let d = hall_detail::from(p);
            assert!(seen.insert(d), "{d:?} for two problems");
            assert!(!C_ONLY.contains(&d), "{p:?} maps to the C-only {d:?}");
            assert_eq!(d.problem(), Some(p));
            assert_eq!(d.description(), p.description());
        }
        for (d, _) in CODES {
            assert_eq!(d.problem().is_none(), C_ONLY.contains(&d), "{d:?}");
            assert!(!d.description().is_empty(), "{d:?}");
        }
        assert_eq!(seen.len() + C_ONLY.len(), CODES.len());
    }
}
