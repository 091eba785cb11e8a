//! The tracer's settings as C writes them: `hall_settings`, its enums and defaults
//! (`hall_settings_init`), and their conversion to hall's own [`Settings`], validated.

use super::{Fail, hall_attenuation, hall_status, output};
use super::{hall_detail, hall_field};
use crate::offset::Offset;
use crate::settings::{Bottom, ErrorUnit, Medium, Settings};

/// How secondary rays start off a surface (`uint32_t` in C).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum hall_offset {
    /// Off the surface along the geometric normal by the hit's error bound: the host's
    /// (`hall_hit.error`), or, when the host gives 0, the bound hall derives from the ray,
    /// γ₄₀·(|o| + |t·d|) (see `hall_hit.error`). Scale invariant: no fixed distance, no absolute
    /// floor, so thin features near the origin keep both faces.
    Robust = 0,
    /// A fixed distance `fixed_offset` along the geometric normal (for comparison; fails at
    /// large coordinates).
    Fixed = 1,
}

/// What a branch cut by depth or ε returns (`uint32_t` in C).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum hall_bottom {
    /// Black.
    Black = 0,
    /// The background in the branch's direction.
    Background = 1,
    /// The ambient light.
    Ambient = 2,
}

/// The shading step (`uint32_t` in C).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum hall_shader {
    /// Hall & Greenberg, as each material chooses its Fresnel factors and lobes.
    Hall = 0,
    /// Phong highlights in Whitted's tree, Fresnel at normal incidence.
    Phong = 1,
}

c_enum!(hall_offset { Robust, Fixed });
c_enum!(hall_bottom {
    Black,
    Background,
    Ambient
});
/// The unit of `hall_settings.error_budget` (`uint32_t` in C; Rust's `ErrorUnit`).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum hall_error_unit {
    /// Absolute, in every channel of linear RGB.
    Linear = 0,
    /// Codes of 8-bit sRGB at the ray's own value (clipped to [0, 1], before rounding): 0.5
    /// keeps every channel of each ray's color within half a code of its deep tree's.
    Srgb8 = 1,
}

c_enum!(hall_shader { Hall, Phong });
c_enum!(hall_error_unit { Linear, Srgb8 });

/// The tracer's settings. Fill them with `hall_settings_init(&s, sizeof s)` (the defaults,
/// `size` set), then set the fields to change; with `size = sizeof(hall_settings)` every field
/// is taken as given, so ε = 0 and depth 0 are expressible. A wholly zeroed struct (`size` 0 and
/// every other byte 0) also means the defaults. The traps that gives are errors, not silent
/// defaults: `size` 0 with any other field set is `HALL_DETAIL_SIZE_NOT_SET`, and a zeroed
/// struct with `size` set but not filled by `hall_settings_init` has `outside_ior` 0, which is
/// `HALL_DETAIL_SETTINGS_NOT_INITIALIZED` (both name the field).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct hall_settings {
    /// `sizeof(hall_settings)`, or 0 in a wholly zeroed struct for the defaults.
    pub size: u32,
    /// Deepest level traced; the primary ray is 0. Capped at `HALL_MAX_DEPTH_CAP`.
    pub max_depth: u32,
    /// A branch is traced only if its weight is above zero and at least epsilon (≥ 0, finite).
    pub epsilon: f32,
    /// A `hall_offset` value.
    pub offset: u32,
    /// The distance of `HALL_OFFSET_FIXED` (≥ 0, finite).
    pub fixed_offset: f32,
    /// A `hall_bottom` value.
    pub bottom: u32,
    /// A `hall_shader` value.
    pub shader: u32,
    /// Absolute index of the medium around everything (`HALL_IOR_AIR`, dry air at 20 °C and
    /// 101325 Pa, 1.0002724, by default; positive and finite, and 0 is reported as a struct not
    /// filled by `hall_settings_init`).
    pub outside_ior: f32,
    /// Attenuation of the outside medium (its `value` finite and ≥ 0).
    pub outside_attenuation: hall_attenuation,
    /// The most rays one primary ray's tree may cast (all kinds together, shadow rays
    /// included): the tree never casts more. A branch past it is cut as ε cuts branches, and a
    /// node that cannot afford a shadow ray for each light casts those of the lights that could
    /// add the most (largest channel of path weight × unshadowed color; ties to the earlier
    /// light) and cuts the rest (`hall_counters.cut_by_budget`, `cut_weight`). Host calls: one
    /// `intersect` or `occlusion` callback per ray, so at most `ray_budget` of them per primary
    /// ray; with a NULL occlusion callback each shadow ray's walk makes at most 64
    /// `intersect` calls (`hall::scene::MAX_OCCLUDERS`), so at most 64 × `ray_budget` − 63 in all
    /// (4,194,241 at the default); `background_fn` at most once per ray and cut branch on top.
    /// 65,536 by default; 0: no budget (and no bound).
    pub ray_budget: u32,
    /// Wavelength bands a transmitted ray splits into at a dispersive material
    /// (`hall_scene_desc.dispersions`), at most 64; 0 turns dispersion off. 12 by default.
    pub bands: u32,
    /// The light ε (≥ 0, finite): at each hit, a light whose weight (what it could add, as a
    /// fraction of its intensity, times the path weight) is below it gets no shadow ray and adds
    /// nothing there (counted in `hall_counters.cut_by_epsilon`). `HALL_DEFAULT_LIGHT_EPSILON`
    /// (2⁻²⁴) by default, which skips only lights below the resolution of an f32 of their own
    /// intensity; 0 casts a shadow ray for every light that adds anything; a value equal to
    /// `epsilon` cuts shadow rays as ε cuts branches.
    pub light_epsilon: f32,
    /// The error budget (≥ 0, finite; 0, the default: none): a target for each primary ray's
    /// truncation error, absolute, in every channel of linear RGB. With a target the tree cuts
    /// a branch or a light only while what the cuts could have added (each cut's weight times
    /// the scene's radiance bound, a light's exact share) fits in it, and `epsilon` and
    /// `light_epsilon` are not used; the depth limit and `ray_budget` stay hard limits and
    /// count against it (`hall_counters.over_budget` counts the rays they put over).
    /// Rust's `Settings::error_budget` gives the argument. The C scene declares no radiance
    /// bound (its background and per-hit diffuse colors have none), so through the C ABI every
    /// cut branch's charge is infinite: no branch is cut but by depth or the ray budget, and
    /// only lights are cut by the budget. Added in ABI 2 (a negative, NaN or infinite value:
    /// `HALL_DETAIL_ERROR_BUDGET`).
    pub error_budget: f32,
    /// A `hall_error_unit` value: the unit of `error_budget`, `HALL_ERROR_UNIT_LINEAR` (the
    /// default) or `HALL_ERROR_UNIT_SRGB8` (display-referred: codes of 8-bit sRGB at each
    /// ray's own value; Rust's `ErrorUnit::Srgb8` gives the argument). Another value is
    /// `HALL_DETAIL_SETTINGS_VALUE` with the field named.
    pub error_unit: u32,
}

/// Writes the default settings to `*out`, `size` included: depth 12, ε = 1/1024, robust
/// offsets, fixed distance 1e-4 if selected, black at the bottom, the Hall shader, air outside,
/// a ray budget of 65,536, 12 wavelength bands, a light ε of 2⁻²⁴, no error budget (in linear
/// units). Call it as `hall_settings_init(&s, sizeof s)`, then set the fields to change: `size`
/// is the caller's `sizeof(hall_settings)`, so that hall never writes past a struct of another
/// header.
///
/// Returns `HALL_STATUS_OK`, `HALL_STATUS_NULL_ARGUMENT` (NULL `out`) or
/// `HALL_STATUS_INVALID_ARGUMENT` (a misaligned `out`, or a `size` other than this library's
/// `sizeof(hall_settings)`: nothing is written).
///
/// # Safety
/// `out` NULL or writable for `size` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hall_settings_init(out: *mut hall_settings, size: usize) -> hall_status {
    // SAFETY: the caller's contract: `out` is writable for `size` bytes, checked to be the
    // struct's size.
    unsafe {
        output(out, core::ptr::null_mut(), || {
            if size != size_of::<hall_settings>() {
                return Err(hall_status::InvalidArgument.into());
            }
            Ok(defaults())
        })
    }
}

impl hall_settings {
    /// The default settings with every field of this layout (Rust: what `hall_settings_init`
    /// writes with `sizeof(hall_settings)`).
    #[must_use]
    pub fn defaults() -> Self {
        defaults()
    }
}

pub(super) fn defaults() -> hall_settings {
    let s = Settings::default();
    hall_settings {
        size: size_of::<hall_settings>() as u32,
        max_depth: s.max_depth,
        epsilon: s.epsilon,
        offset: hall_offset::Robust as u32,
        fixed_offset: 1e-4,
        bottom: hall_bottom::Black as u32,
        shader: hall_shader::Hall as u32,
        outside_ior: s.outside.ior,
        outside_attenuation: hall_attenuation::default(),
        ray_budget: s.ray_budget,
        bands: s.bands,
        light_epsilon: s.light_epsilon,
        error_budget: s.error_budget,
        error_unit: hall_error_unit::Linear as u32,
    }
}

/// The settings a host's struct holds, checked; `s` is already read whole (by
/// [`super::sized_arg`]).
pub(super) fn settings_from(s: &hall_settings) -> Result<(Settings, hall_shader), Fail> {
    // No medium has index 0, and a zeroed struct holds it: a host that set only some fields of
    // a zeroed struct is told to start from `hall_settings_init` (not that the index it never
    // touched is out of range).
    if s.outside_ior == 0.0 {
        return Err(
            Fail::arg(hall_detail::SettingsNotInitialized).field(hall_field::SettingsOutsideIor)
        );
    }
    let value = |field| move |_| Fail::arg(hall_detail::SettingsValue).field(field);
    let offset = match hall_offset::try_from(s.offset).map_err(value(hall_field::SettingsOffset))? {
        hall_offset::Robust => Offset::Robust,
        hall_offset::Fixed => Offset::Fixed(s.fixed_offset),
    };
    let bottom = match hall_bottom::try_from(s.bottom).map_err(value(hall_field::SettingsBottom))? {
        hall_bottom::Black => Bottom::Black,
        hall_bottom::Background => Bottom::Background,
        hall_bottom::Ambient => Bottom::Ambient,
    };
    let shader = hall_shader::try_from(s.shader).map_err(value(hall_field::SettingsShader))?;
    let error_unit = match hall_error_unit::try_from(s.error_unit)
        .map_err(value(hall_field::SettingsErrorUnit))?
    {
        hall_error_unit::Linear => ErrorUnit::Linear,
        hall_error_unit::Srgb8 => ErrorUnit::Srgb8,
    };
    let attenuation = super::attenuation_from(&s.outside_attenuation)
        .map_err(value(hall_field::SettingsOutsideAttenuationKind))?;
    let settings = Settings {
        max_depth: s.max_depth,
        epsilon: s.epsilon,
        offset,
        bottom,
        outside: Medium {
            ior: s.outside_ior,
            attenuation,
        },
        ray_budget: s.ray_budget,
        bands: s.bands,
        light_epsilon: s.light_epsilon,
        error_budget: s.error_budget,
        error_unit,
    };
    settings.validate()?;
    Ok((settings, shader))
}

// The layouts C sees; tests/c/bad_input.c and examples/c/host.cpp assert the same numbers.
const _: () = {
    assert!(size_of::<hall_settings>() == 68);
};
