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
    /// The error budget: a target, per primary ray, for its truncation error (absolute, in
    /// every channel of linear RGB), or 0 (the default) for none. With a target the tree cuts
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
    /// Negative, NaN or infinite: [`Problem::ErrorBudget`].
    pub error_budget: f32,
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
