//! The tracer's settings ([`Settings`]: depth, ε, offsets, the bottom of the tree, the outside
//! medium, the budgets). What a trace reports is the tracer's ([`crate::tracer::Trace`],
//! [`crate::tracer::ColorTrace`], [`crate::tracer::Counters`]).

use crate::attenuation::Attenuation;
use crate::error::{Problem, TraceError};
use crate::offset::Offset;
use crate::optics::ior;

/// No setting of [`Settings::max_depth`] can exceed this.
pub const MAX_DEPTH_CAP: u32 = 32;

/// A medium a ray can be inside: its index and the attenuation of segments through it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Medium {
    /// Absolute refractive index (relative to vacuum).
    pub ior: f32,
    /// Attenuation over distance inside it.
    pub attenuation: Attenuation,
}

impl Medium {
    /// Dry air at 20 °C and 101 325 Pa ([`ior::AIR`], absolute index 1.000 272 4 at the d line:
    /// the air glass catalogs quote their indices relative to), clear. Non-dispersive: every
    /// wavelength sees the d line's index (air's own is 6.7e-6 above it at 380 nm and 1.9e-6
    /// below it at 780 nm).
    pub const AIR: Self = Self {
        ior: ior::AIR,
        attenuation: Attenuation::None,
    };
    /// Vacuum (index 1), clear.
    pub const VACUUM: Self = Self {
        ior: ior::VACUUM,
        attenuation: Attenuation::None,
    };
}

/// What a branch cut off by the depth limit or by ε returns in place of its subtree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Bottom {
    /// Nothing: the cut subtree contributes black (Whitted's choice; biased dark).
    #[default]
    Black,
    /// The scene's background in the branch's direction, as if the ray escaped.
    Background,
    /// The scene's ambient light Ia: the model's own estimate of light arriving from anywhere.
    Ambient,
}

/// The unit of [`Settings::error_budget`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ErrorUnit {
    /// Absolute, in every channel of linear RGB: the budget bounds how far each channel of a
    /// ray's color may be from its deep tree's.
    #[default]
    Linear,
    /// Display-referred, in codes of 8-bit sRGB at the ray's own value: a budget of 0.5 keeps
    /// each channel of the ray's color, clipped to \[0, 1\] and sRGB-encoded as
    /// [`Rgb::to_srgb8`](crate::Rgb::to_srgb8) encodes it (before rounding to a code), within
    /// half a code of its deep tree's. The target follows the ray's color: a cut is paid for by
    /// what its charge would move the darkest channel of the color found so far (a lower bound
    /// of the final one, since every term is ≥ 0), so bright rays may cut more than dark ones,
    /// and a ray is never dimmed or brightened by more than the budget in codes. See
    /// [`srgb_room`] for the argument.
    Srgb8,
}

/// The largest error e ≥ 0 in linear units (rounded down by 10⁻⁶ relative) that moves an
/// sRGB-encoded channel of value t ≥ `a` by at most `codes` 8-bit codes, whichever way: with
/// E the sRGB transfer function clipped to \[0, 1\] (IEC 61966-2-1, in f64) and h = `codes`/255,
/// E(a + e) − E(a) ≤ h, which is the room at any t ≥ a because E is concave (its slope never
/// rises: 12.92 up to 0.0031308, 12.73 just above, then falling). So when a ray's color and
/// its deep tree's differ by at most e in a channel and both are at least `a` there, their
/// encodings differ by at most h. `f64::INFINITY` when E(a) + h ≥ 1 (both values then encode
/// within h of white or clip to it); 0 for `codes` = 0, NaN or negative `a` treated as 0.
#[must_use]
pub fn srgb_room(a: f64, codes: f64) -> f64 {
    let a = if a > 0.0 { a.min(1.0) } else { 0.0 };
    if !(codes > 0.0) {
        return 0.0;
    }
    let encode = |x: f64| {
        if x <= 0.003_130_8 {
            12.92 * x
        } else {
            1.055 * x.powf(1.0 / 2.4) - 0.055
        }
    };
    let decode = |y: f64| {
        if y <= 0.040_45 {
            y / 12.92
        } else {
            ((y + 0.055) / 1.055).powf(2.4)
        }
    };
    let up = encode(a) + codes / 255.0;
    if up >= 1.0 {
        return f64::INFINITY;
    }
    ((decode(up) - a) * (1.0 - 1e-6)).max(0.0)
}

/// The tracer's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// The deepest level traced; the primary ray is level 0 (so 0 traces no secondary ray).
    /// Clamped to [`MAX_DEPTH_CAP`].
    pub max_depth: u32,
    /// A branch is traced only if its weight is above zero and at least `epsilon`. 0 traces
    /// every branch with a non-zero weight. Shadow rays have their own threshold,
    /// [`light_epsilon`](Self::light_epsilon).
    pub epsilon: f32,
    /// How secondary rays start off a surface.
    pub offset: Offset,
    /// What a cut branch returns.
    pub bottom: Bottom,
    /// The medium around everything (air by default).
    pub outside: Medium,
    /// The most rays one primary ray's tree may cast (primary, shadow, reflected and
    /// transmitted, counted together): the tree never casts more. A branch that would exceed it
    /// is cut as ε cuts branches, and a node that cannot afford a shadow ray for each of its
    /// lights casts those of the lights that could add the most (max_c(w·c) for the path
    /// weight `w` and the light's unshadowed color `c`; ties to the earlier light of the list)
    /// and cuts the others; each cut counts in [`Counters::cut_by_budget`](crate::tracer::Counters::cut_by_budget) and its weight in
    /// [`Counters::cut_weight`](crate::tracer::Counters::cut_weight). The primary ray itself is always cast, so a budget of 1 casts
    /// it alone. A node shades its lights before its children, so where the budget runs out
    /// the shadow rays of the node that reaches it come before deeper branches. Until a tree
    /// is within one node's lights of its budget, nothing changes, bit for bit.
    ///
    /// **Host calls.** Each ray is one query of the host: `intersect` for primary, reflected
    /// and transmitted rays, `occlusion` for shadow rays. A scene that keeps the default
    /// occlusion ([`occlusion_by_closest_hit`](crate::scene::occlusion_by_closest_hit), which
    /// the C ABI also uses when the occlusion callback is NULL) makes at most
    /// [`MAX_OCCLUDERS`](crate::scene::MAX_OCCLUDERS) (64) `intersect` calls per shadow ray. So
    /// one primary ray makes at most `ray_budget` geometric queries, and with the default walk
    /// at most 64 × `ray_budget` − 63 `intersect` calls (4,194,241 at the default budget); the
    /// background is asked at most once per ray and cut branch on top of those.
    ///
    /// The default, [`DEFAULT_RAY_BUDGET`], is far above what the example scenes reach; 0 means
    /// no budget (and no bound).
    pub ray_budget: u32,
    /// How many wavelength bands a transmitted ray splits into where it crosses a dispersive
    /// interface (a material whose [`dispersion`](crate::Material::dispersion) is not
    /// [`Dispersion::None`](crate::Dispersion::None); see [`crate::spectral`]): at most
    /// [`MAX_BANDS`](crate::spectral::MAX_BANDS). 0 turns dispersion off (every material refracts
    /// with its RGB `ior`). The default, [`DEFAULT_BANDS`], is chosen from the measured error
    /// against 64 bands. A scene without a dispersive material traces the same tree, bit for
    /// bit, whatever this is.
    pub bands: u32,
    /// The light ε: at each hit, a light whose weight is below it gets no shadow ray and adds
    /// nothing there. The weight is max_c(w_c · c_c) / max_c(I_c), for the hit's path weight
    /// `w`, the light's unshadowed color `c` there (what the shader returns before the shadow
    /// ray) and its intensity `I`: the light could add at most that weight times its largest
    /// channel. Cut lights count in [`Counters::cut_by_epsilon`](crate::tracer::Counters::cut_by_epsilon) and their weights in
    /// [`Counters::cut_weight`](crate::tracer::Counters::cut_weight), so the bound on what cutting loses holds for them too.
    ///
    /// The default, [`DEFAULT_LIGHT_EPSILON`] (2⁻²⁴), skips only lights that could add less than
    /// one part in 2²⁴ of their own intensity, below the resolution of an f32 of that
    /// intensity: the tail of a sharp highlight's lobe, which is tiny but not zero over most of
    /// the hemisphere. On the example scenes it leaves out a large share of the shadow rays and
    /// moves no error of docs/tradeoff.md but those of the deepest ε = 0 configurations, and
    /// those barely (docs/performance.md, "Current figures", has the counts and errors). The
    /// Hall shader ([`HallShader`](crate::HallShader), with the exact powers) cuts most such
    /// lights before shading them, by a bound on the highlight's lobe, and only lights this
    /// test would cut, so no color changes (a host's shader shades every light and the test
    /// cuts it). 0 casts a shadow ray for every light that adds anything at all (what hall did
    /// before 0.4). Setting it to [`epsilon`](Self::epsilon) cuts shadow rays as ε cuts
    /// branches, which trades error for time (docs/tradeoff.md, rows `light-eps=`). Negative,
    /// NaN or infinite: [`Problem::LightEpsilon`].
    pub light_epsilon: f32,
    /// The error budget: a target, per primary ray, for its truncation error (in the unit of
    /// [`error_unit`](Self::error_unit): absolute in every channel of linear RGB by default, or
    /// codes of 8-bit sRGB at the ray's own value), or 0 (the default) for none. With a target the tree cuts
    /// a branch or a light only while what the cuts could have added fits in it, and `epsilon`
    /// and `light_epsilon` are not used:
    ///
    /// - each cut is charged what it could have lost: a branch its weight (largest channel)
    ///   times the scene's radiance bound at its depth
    ///   ([`RadianceBound::at_depth`](crate::bound::RadianceBound::at_depth)), a light
    ///   max_c(w·c) for the path weight `w` and its unshadowed color `c` there;
    /// - in the order the tree meets them (depth first, a node's lights before its children),
    ///   a branch or a light is cut when its charge fits in what is left of the target (the
    ///   target minus every charge so far) and traced otherwise (counted in
    ///   [`Counters::cut_by_epsilon`](crate::tracer::Counters::cut_by_epsilon));
    /// - the depth limit and the ray budget stay hard limits: what they cut is charged too,
    ///   whether it fits or not;
    /// - once the charges exceed the target (only the hard limits can put them there), no
    ///   tracing brings the ray back within it, so the rest of its tree is cut as the fixed
    ///   settings cut it (`epsilon` and `light_epsilon`), each cut still charged: a ray that
    ///   cannot be certified costs what it costs without a budget, not a tree traced whole.
    ///
    /// **Why it holds.** Every cut's error is at most its charge (the bound of
    /// [`Counters::cut_bound`](crate::tracer::Counters::cut_bound)), so the ray's error is at most the sum of the charges, which is
    /// [`Counters::cut_bound`](crate::tracer::Counters::cut_bound); cuts of choice are made only while that sum stays within the
    /// target, so the sum exceeds the target only by what the hard limits cut (and the cuts
    /// made after them), and then the trace says so ([`Counters::over_budget`](crate::tracer::Counters::over_budget)). The charges are in f64, added in the order
    /// of the test, so the test and the reported bound agree.
    ///
    /// Branch charges need the scene's radiance bound: with the plain traces (which know none)
    /// no branch fits, and the tree traces every branch down to the depth limit, whose cuts
    /// then put the ray over budget; use [`Tracer::trace_bounded`](crate::Tracer::trace_bounded)
    /// and [`Tracer::trace_color_bounded_into`](crate::Tracer::trace_color_bounded_into) (the
    /// image API's [`render_image_bounded`](crate::render::render_image_bounded) does).
    /// With [`ErrorUnit::Srgb8`] the target a cut must fit in is not fixed: it is
    /// [`srgb_room`] at the darkest channel of the color the tree has found so far from terms
    /// an uncut tree has too (local colors and misses), which only grows as the tree goes on,
    /// so a cut that fitted still fits at the end; the argument is in [`srgb_room`]'s docs.
    /// Negative, NaN or infinite: [`Problem::ErrorBudget`].
    pub error_budget: f32,
    /// The unit of `error_budget`: absolute linear RGB (the default) or 8-bit sRGB codes at
    /// the ray's value ([`ErrorUnit`]).
    pub error_unit: ErrorUnit,
}

/// The default [`Settings::bands`]: 12 wavelength bands, the fewest whose mean error against 64
/// bands is below 1/255 on the prism and diamond scenes (docs/tradeoff.md, "Spectral bands").
pub const DEFAULT_BANDS: u32 = 12;

/// The default [`Settings::light_epsilon`]: 2⁻²⁴ (5.96 × 10⁻⁸), half of `f32::EPSILON`. A
/// light that could add less than this fraction of its own intensity at a hit gets no shadow
/// ray.
pub const DEFAULT_LIGHT_EPSILON: f32 = 1.0 / 16_777_216.0;

/// The default [`Settings::ray_budget`]: 65,536 rays per primary ray.
pub const DEFAULT_RAY_BUDGET: u32 = 1 << 16;

impl Default for Settings {
    /// Depth 12, ε = 1/1024, robust offsets, black at the bottom, air outside, a budget of
    /// [`DEFAULT_RAY_BUDGET`] rays per primary ray, [`DEFAULT_BANDS`] wavelength bands, a
    /// light ε of [`DEFAULT_LIGHT_EPSILON`].
    fn default() -> Self {
        Self {
            max_depth: 12,
            epsilon: 1.0 / 1024.0,
            offset: Offset::Robust,
            bottom: Bottom::Black,
            outside: Medium::AIR,
            ray_budget: DEFAULT_RAY_BUDGET,
            bands: DEFAULT_BANDS,
            light_epsilon: DEFAULT_LIGHT_EPSILON,
            error_budget: 0.0,
            error_unit: ErrorUnit::Linear,
        }
    }
}

impl Settings {
    /// Checks the settings, as [`Tracer::new`](crate::Tracer::new) does once.
    ///
    /// # Errors
    /// [`TraceError::InvalidSettings`] with [`Problem::Epsilon`], [`Problem::LightEpsilon`],
    /// [`Problem::ErrorBudget`],
    /// [`Problem::FixedOffset`] (a
    /// fixed offset negative, NaN or beyond [`MAX_COORDINATE`](crate::offset::MAX_COORDINATE)),
    /// [`Problem::OutsideIndex`], [`Problem::OutsideAttenuation`] or [`Problem::Bands`].
    pub fn validate(&self) -> Result<(), TraceError> {
        let bad = |p| Err(TraceError::InvalidSettings(p));
        if !(self.epsilon >= 0.0 && self.epsilon.is_finite()) {
            return bad(Problem::Epsilon);
        }
        if !(self.light_epsilon >= 0.0 && self.light_epsilon.is_finite()) {
            return bad(Problem::LightEpsilon);
        }
        if !(self.error_budget >= 0.0 && self.error_budget.is_finite()) {
            return bad(Problem::ErrorBudget);
        }
        if let Offset::Fixed(e) = self.offset
            && !(0.0..=crate::offset::MAX_COORDINATE).contains(&e)
        {
            return bad(Problem::FixedOffset);
        }
        if !crate::optics::valid_index(self.outside.ior) {
            return bad(Problem::OutsideIndex);
        }
        if let Attenuation::Exponential(c) | Attenuation::Glassner(c) = self.outside.attenuation
            && !c.is_finite_non_negative()
        {
            return bad(Problem::OutsideAttenuation);
        }
        if self.bands > crate::spectral::MAX_BANDS {
            return bad(Problem::Bands);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::srgb_room;

    /// IEC 61966-2-1's encoding in f64, clipped to [0, 1] (the reference the room is checked
    /// against; `srgb_room` has its own copy).
    fn encode(x: f64) -> f64 {
        let x = x.clamp(0.0, 1.0);
        if x <= 0.003_130_8 {
            12.92 * x
        } else {
            1.055 * x.powf(1.0 / 2.4) - 0.055
        }
    }

    /// The room moves the encoding by at most the codes asked for, from its base and from any
    /// brighter base (the concavity the display-referred budget rests on), and it is tight:
    /// 1 % more moves the base by more. Swept over bases from 10⁻¹⁰ to 1 (both sides of the
    /// transfer function's linear segment) and budgets from a hundredth of a code to 64 codes.
    #[test]
    fn the_srgb_room_moves_no_channel_by_more_than_the_budget() {
        let mut finite = 0;
        for codes in [0.01, 0.5, 1.0, 8.0, 64.0] {
            let h = codes / 255.0;
            for i in 0..=4000 {
                let a = 10f64.powf(-10.0 + 10.0 * f64::from(i) / 4000.0);
                let e = srgb_room(a, codes);
                assert!(e >= 0.0, "{a} {codes}");
                if e.is_infinite() {
                    assert!(encode(a) + h >= 1.0, "{a} {codes}");
                    continue;
                }
                finite += 1;
                for t in [a, a * 1.5, a * 4.0, a + 0.01] {
                    let moved = encode(t + e) - encode(t);
                    assert!(
                        moved <= h * (1.0 + 1e-12),
                        "{a} {codes} at {t}: {moved} > {h}"
                    );
                }
                assert!(
                    encode(a + e * 1.01) - encode(a) > h,
                    "{a} {codes}: not tight"
                );
            }
        }
        assert!(finite > 15_000);
        // Edge cases: no budget, a black base (the linear segment's room), a NaN base.
        assert_eq!(srgb_room(0.5, 0.0), 0.0);
        let dark = srgb_room(0.0, 0.5);
        assert!((dark - 0.5 / 255.0 / 12.92).abs() < 1e-9, "{dark}");
        assert_eq!(srgb_room(f64::NAN, 0.5), dark);
        assert_eq!(srgb_room(1.0, 0.5), f64::INFINITY);
    }
}
