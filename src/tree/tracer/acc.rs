//! What a trace adds up: its color, its breakdowns (or none) and its first problem.

use super::*;

/// Where a node sits relative to the root, for [`Trace::first_hit`].
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Branch {
    Root,
    Reflected,
    Transmitted,
}

/// What a trace keeps besides its color, counters and first hit: the six-term breakdowns of
/// [`Tracer::trace`] ([`Breakdowns`]), or nothing ([`ColorOnly`], [`Tracer::trace_color`]). A
/// type parameter, so the color-only tree compiles with no breakdown code in it.
pub(super) trait Breakdown: Default {
    /// Whether the node's six local terms are built at all.
    const ON: bool;
    /// Whether the primary ray's first hit is kept ([`Trace::first`]).
    const FIRST: bool = true;
    /// Adds radiance `c` brought back by a ray of `kind` that did not hit (escaped or cut).
    #[inline]
    fn leaf(&mut self, kind: RayKind, branch: Branch, c: Rgb) {
        let _ = (kind, branch, c);
    }
    /// Adds a node's local terms, already weighted by its path, whose sum is `lc`.
    #[inline]
    fn local(&mut self, branch: Branch, weighted: &Terms, lc: Rgb) {
        let _ = (branch, weighted, lc);
    }
}

/// No breakdowns: the color alone.
#[derive(Default)]
pub(super) struct ColorOnly;

impl Breakdown for ColorOnly {
    const ON: bool = false;
}

/// The color alone, and no first hit ([`Tracer::trace_color_into`]).
#[derive(Default)]
pub(super) struct Bare;

impl Breakdown for Bare {
    const ON: bool = false;
    const FIRST: bool = false;
}

/// The six terms over the tree and at the first hit, and the background seen directly.
#[derive(Default)]
pub(super) struct Breakdowns {
    pub(super) terms: Terms,
    pub(super) first_hit: Terms,
    pub(super) background: Rgb,
}

impl Breakdown for Breakdowns {
    const ON: bool = true;

    #[inline]
    fn leaf(&mut self, kind: RayKind, branch: Branch, c: Rgb) {
        match kind {
            RayKind::Primary => self.background += c,
            RayKind::Reflection => self.terms.specular_reflection_surfaces += c,
            RayKind::Transmission | RayKind::Shadow => {
                self.terms.specular_transmission_surfaces += c;
            }
        }
        match branch {
            Branch::Root => {}
            Branch::Reflected => self.first_hit.specular_reflection_surfaces += c,
            Branch::Transmitted => self.first_hit.specular_transmission_surfaces += c,
        }
    }

    #[inline]
    fn local(&mut self, branch: Branch, weighted: &Terms, lc: Rgb) {
        self.terms.accumulate(weighted);
        match branch {
            Branch::Root => self.first_hit.accumulate(weighted),
            Branch::Reflected => self.first_hit.specular_reflection_surfaces += lc,
            Branch::Transmitted => self.first_hit.specular_transmission_surfaces += lc,
        }
    }
}

/// What a trace adds up, and the first problem it met. The counters are the caller's, added to
/// in place (one primary ray's trace adds to a pixel's or a row's sum without a copy);
/// `base` is what they counted before this trace, for the per-tree ray budget.
pub(super) struct Acc<'c, B> {
    pub(super) color: Rgb,
    pub(super) breakdown: B,
    pub(super) counters: &'c mut Counters,
    pub(super) base: u64,
    /// The scene's radiance bound by the depth of a cut branch
    /// ([`RadianceBound::at_depth`](crate::bound::RadianceBound::at_depth)).
    pub(super) levels: &'c [f32; crate::bound::DEPTHS],
    /// What this trace's cuts were charged so far: added to [`Counters::cut_bound`] when the
    /// trace ends, and what the error budget tests against.
    pub(super) spent: f64,
    /// With a display-referred error budget: what cut branches returned (their bottoms),
    /// held back from `color` until the trace ends, so that `color` holds only terms an uncut
    /// tree has too (the local colors and the misses), a lower bound of that tree's color in
    /// every channel, which the budget's target is read from.
    pub(super) deferred: Rgb,
    pub(super) first: Option<FirstHit>,
    pub(super) error: Option<TraceError>,
}

impl<'c, B: Breakdown> Acc<'c, B> {
    #[inline]
    pub(super) fn new(counters: &'c mut Counters, levels: &'c [f32; crate::bound::DEPTHS]) -> Self {
        Self {
            levels,
            spent: 0.0,
            deferred: Rgb::BLACK,
            color: Rgb::BLACK,
            breakdown: B::default(),
            base: counters.rays(),
            counters,
            first: None,
            error: None,
        }
    }

    /// Charges a cut that could have lost `loss` to what this trace spent.
    #[inline(always)]
    pub(super) fn charge(&mut self, loss: f64) {
        self.spent += loss;
    }

    /// Keeps the first problem a scene's answer had.
    #[cold]
    #[inline(never)]
    pub(super) fn fail(&mut self, problem: Problem, kind: RayKind, depth: u32) {
        if self.error.is_none() {
            self.error = Some(TraceError::InvalidHit {
                problem,
                kind,
                depth,
            });
        }
    }

    /// Adds radiance `c` that a cut branch of `kind` returned, as [`Acc::add_leaf`], with its
    /// color held back in `deferred` (a display-referred budget reads `color` as a lower bound).
    #[cold]
    pub(super) fn defer_leaf(&mut self, kind: RayKind, branch: Branch, c: Rgb) {
        self.deferred = self.deferred.add_nn(c);
        self.breakdown.leaf(kind, branch, c);
    }

    /// Adds radiance `c` brought back by a ray of `kind` that did not hit (escaped or cut).
    #[inline]
    pub(super) fn add_leaf(&mut self, kind: RayKind, branch: Branch, c: Rgb) {
        self.color = self.color.add_nn(c);
        self.breakdown.leaf(kind, branch, c);
    }
}
