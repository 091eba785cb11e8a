//! The light loops: each light sampled, shaded unshadowed, cut by the light ε, and its
//! shadow ray.

use super::*;

impl<Sh: Shader> Tracer<Sh> {
    /// The local color: ambient, and one shadow ray per light that could contribute. The six
    /// terms go to `terms` as well when the trace keeps them (`B::ON`); the color is summed the
    /// same way either way, so both traces return it bit for bit.
    ///
    /// A node whose tree can still afford a shadow ray for every light of the scene (the common
    /// case: the budget is far from used up, or there is none) takes the loop with no budget in
    /// it; one that cannot takes [`Tracer::direct_light_rationed`].
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub(super) fn direct_light<S: Scene + ?Sized, B: Breakdown>(
        &self,
        ctx: &Ctx<'_, S>,
        m: &Material,
        f: &Frame,
        node: &Node,
        w: Rgb,
        origins: &mut Origins,
        terms: &mut Terms,
        acc: &mut Acc<B>,
    ) -> Rgb {
        // With a budget (the tree is unrationed otherwise) the rays used never exceed it.
        let afford = || self.budget - (acc.counters.rays() - acc.base);
        if ctx.unrationed || ctx.scene.lights().as_slice().len() as u64 <= afford() {
            return self.direct_light_gated(ctx, m, f, node, w, origins, terms, acc, &mut Open);
        }
        let afford = afford();
        self.direct_light_rationed(ctx, m, f, node, w, origins, terms, acc, afford)
    }

    /// The local color at a node that can afford only `afford` more shadow rays, fewer than the
    /// scene has lights: the lights that would get a shadow ray are ranked by what they could
    /// add, max_c(w·c) for the path weight `w` and the light's unshadowed color `c` (largest
    /// first, ties to the earlier light of the list), and the first `afford` of them get theirs.
    /// Each of the others counts in [`Counters::cut_by_budget`] and its weight,
    /// max_c(w·c) / max_c(I), in [`Counters::cut_weight`]. When no more than `afford` lights
    /// would get a shadow ray after all, every one does, and the color is the unrationed
    /// loop's, bit for bit.
    ///
    /// Such a node first counts the lights that would cast, in one pass that shades them
    /// unshadowed and casts nothing. The ranking, when it is needed, allocates nothing: the
    /// `afford`-th largest contribution is found by bisection on its bits, each step another
    /// such pass (31 at most), and it happens at most once per tree: the node that ranks spends
    /// the rest of the budget, so every node after it is cut before it starts.
    #[allow(clippy::too_many_arguments)]
    #[cold]
    #[inline(never)]
    fn direct_light_rationed<S: Scene + ?Sized, B: Breakdown>(
        &self,
        ctx: &Ctx<'_, S>,
        m: &Material,
        f: &Frame,
        node: &Node,
        w: Rgb,
        origins: &mut Origins,
        terms: &mut Terms,
        acc: &mut Acc<B>,
        afford: u64,
    ) -> Rgb {
        // How many lights would get a shadow ray with a contribution of at least `at` (bits):
        // the loop itself, counting into scratch counters and casting nothing.
        let (levels, spent, color) = (acc.levels, acc.spent, acc.color);
        let survey = |at: u32, origins: &mut Origins| {
            let mut scratch = Counters::default();
            let mut a = Acc::<B>::new(&mut scratch, levels);
            // The color too: a display-referred budget reads its target from it.
            (a.spent, a.color) = (spent, color);
            let mut gate = Survey { at, count: 0 };
            let mut t = Terms::default();
            self.direct_light_gated(ctx, m, f, node, w, origins, &mut t, &mut a, &mut gate);
            gate.count
        };
        let mut gate = if afford == 0 {
            Ration::NONE
        } else if survey(0, origins) <= afford {
            Ration::ALL
        } else {
            // The largest `at` with at least `afford` lights at or above it is the bits of the
            // `afford`-th largest contribution; `above` counts the lights past it.
            let (mut lo, mut hi, mut above) = (0u32, INFINITE_BITS + 1, 0u64);
            while hi - lo > 1 {
                let mid = lo + (hi - lo) / 2;
                let n = survey(mid, origins);
                if n >= afford {
                    lo = mid;
                } else {
                    (hi, above) = (mid, n);
                }
            }
            Ration {
                at: lo,
                ties: afford - above,
                left: u64::MAX,
            }
        };
        // At most `afford` shadow rays whatever the survey found: with an error budget a
        // light's cut depends on what the cuts before it spent, which the ranked pass's own
        // budget cuts change.
        gate.left = afford;
        self.direct_light_gated(ctx, m, f, node, w, origins, terms, acc, &mut gate)
    }

    /// The light loops of [`Tracer::direct_light`], asking `gate` before each shadow ray.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn direct_light_gated<S: Scene + ?Sized, B: Breakdown, G: Gate>(
        &self,
        ctx: &Ctx<'_, S>,
        m: &Material,
        f: &Frame,
        node: &Node,
        w: Rgb,
        origins: &mut Origins,
        terms: &mut Terms,
        acc: &mut Acc<B>,
        gate: &mut G,
    ) -> Rgb {
        let g = &f.g;
        let ambient = self.shader.ambient(m, g, ctx.ambient);
        let mut color = ambient;
        if B::ON {
            terms.ambient = ambient;
        }
        // What the material has under the shader: which side's lights can show.
        let lobes = self.shader.lobes(m);
        let lit_front = lobes.reflects || lobes.diffuse;
        let lit_back = lobes.transmits;
        if !(lit_front || lit_back) {
            return color;
        }
        // Whether lights are cut (a light ε above 0, or a budget, +∞ here), read once.
        let cut = self.light_epsilon > 0.0;
        if lobes.diffuse_only() {
            return self.diffuse_lights(ctx, m, f, node, w, origins, terms, acc, gate, color);
        }
        // The floor below which the shader may cut a light unshaded: a light's weight is at
        // most max(w) · max_c(c) / max_c(I), so a color below the light ε over max(w) is below
        // the light ε (the shader's `light_color_above`). 0 (no such cut) with the cut off.
        let floor = if cut && self.target == 0.0 {
            self.settings.light_epsilon / w.max_channel()
        } else {
            0.0
        };
        for light in ctx.scene.lights().as_slice() {
            // The material's fields are read where the loop needs them: without this opaque
            // copy of the reference the compiler loads some forty of them before the loop and
            // spills them to the stack, to be reloaded around every host call (measured in
            // docs/performance.md, "Kept"). A performance hint only: `m` is the same reference.
            let m = std::hint::black_box(m);
            let Some(s) = light.sample(f.p) else { continue };
            let nl = g.n.dot(s.l);
            if !((nl > 0.0 && lit_front) || (nl < 0.0 && lit_back)) {
                continue;
            }
            // Shade unshadowed first: a light whose terms are all zero here (outside the
            // transmitted lobe's cone, a highlight that underflows, a black light) needs no
            // shadow ray. Light terms are linear in the intensity (the Shader contract), so the
            // transmittance scales them afterwards.
            // Through a dispersive interface, the transmitted highlight is the bands' sum, each
            // with its own indices (both traces take this path, so they agree bit for bit).
            let spectral = nl < 0.0 && Self::splits(ctx, m, f, node);
            // The full trace asks the shader too, so that both traces cut the same lights and
            // count the same (not through a split, whose bands have their own indices).
            if B::ON
                && cut
                && !spectral
                && self
                    .shader
                    .light_color_above(m, g, &s, floor, Seal)
                    .is_none()
            {
                self.light_cut_unshaded(&s, acc);
                continue;
            }
            let Some((lt, sum)) = self.unshadowed(m, f, node, &s, (spectral, cut, floor), acc)
            else {
                continue;
            };
            if sum.is_black() || (cut && self.light_below_epsilon(w, sum, &s, acc)) {
                continue;
            }
            let Some(vis) = self.shadow(ctx, f, node, origins, &s, acc, (gate, w, sum)) else {
                continue;
            };
            color = color.add_nn(sum.filtered(vis));
            if B::ON {
                terms.specular_reflection_lights += lt.specular_reflection.filtered(vis);
                terms.specular_transmission_lights += lt.specular_transmission.filtered(vis);
                terms.diffuse_lights += lt.diffuse.filtered(vis);
            }
        }
        color
    }

    /// The unshadowed terms of the light of sample `s` (all six only when the trace keeps them,
    /// or through a dispersive interface, whose transmitted highlight is the bands' sum) and
    /// their sum. `None` when the shader cut the light below `floor` unshaded (with the light
    /// cut on, `cut`), counted as such.
    #[inline(always)]
    fn unshadowed<B: Breakdown>(
        &self,
        m: &Material,
        f: &Frame,
        node: &Node,
        s: &LightSample,
        (spectral, cut, floor): (bool, bool, f32),
        acc: &mut Acc<B>,
    ) -> Option<(LightTerms, Rgb)> {
        let g = &f.g;
        let lt = if B::ON || spectral {
            let mut lt = self.shader.light_terms(m, g, s);
            if spectral {
                lt.specular_transmission = self.band_highlight(m, f, node, s);
            }
            lt
        } else {
            LightTerms::default()
        };
        let sum = if B::ON || spectral {
            (lt.specular_reflection + lt.specular_transmission) + lt.diffuse
        } else if !cut {
            self.shader.light_color(m, g, s, Seal)
        } else if let Some(c) = self.shader.light_color_above(m, g, s, floor, Seal) {
            c
        } else {
            self.light_cut_unshaded(s, acc);
            return None;
        };
        Some((lt, sum))
    }

    /// The light loop of a diffuse-only material (see [`Tracer::direct_light_gated`]): lights on
    /// the viewer's side only, each with the diffuse term alone, added to `color` (the ambient).
    /// A loop with no highlight code in it, and so nothing but the shadow query called from it.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn diffuse_lights<S: Scene + ?Sized, B: Breakdown, G: Gate>(
        &self,
        ctx: &Ctx<'_, S>,
        m: &Material,
        f: &Frame,
        node: &Node,
        w: Rgb,
        origins: &mut Origins,
        terms: &mut Terms,
        acc: &mut Acc<B>,
        gate: &mut G,
        mut color: Rgb,
    ) -> Rgb {
        let g = &f.g;
        let cut = self.light_epsilon > 0.0;
        for light in ctx.scene.lights().as_slice() {
            let Some(s) = light.sample(f.p) else { continue };
            if !(g.n.dot(s.l) > 0.0) {
                continue;
            }
            let c = self.shader.diffuse_light_color(m, g, &s, Seal);
            if c.is_black() || (cut && self.light_below_epsilon(w, c, &s, acc)) {
                continue;
            }
            let Some(vis) = self.shadow(ctx, f, node, origins, &s, acc, (gate, w, c)) else {
                continue;
            };
            color = color.add_nn(c.filtered(vis));
            if B::ON {
                terms.diffuse_lights += c.filtered(vis);
            }
        }
        color
    }

    /// Whether the light of sample `s`, whose unshadowed color at this hit is `c` (not black)
    /// and the hit's path weight `w`, is below the light ε ([`Settings::light_epsilon`]): its
    /// weight max_c(w·c) / max_c(I) is, and it is counted as a cut branch.
    #[inline(always)]
    pub(super) fn light_below_epsilon<B: Breakdown>(
        &self,
        w: Rgb,
        c: Rgb,
        s: &LightSample,
        acc: &mut Acc<B>,
    ) -> bool {
        // Every operand is non-negative and not NaN, so the largest channel needs no NaN
        // handling: one `maxss` each. w·c may round up to +∞ (not below anything), and so may
        // an intensity with inverse-square falloff very near its light: then the weight is
        // ∞/∞ = NaN, not below anything either, and the light keeps its shadow ray.
        let max = |a: f32, b: f32| if a > b { a } else { b };
        let wc = max(max(w.r * c.r, w.g * c.g), w.b * c.b);
        let i = max(max(s.intensity.r, s.intensity.g), s.intensity.b);
        // I is not black where c is not (the shader's colors are linear in I), so the weight
        // wc / I is finite or +∞ (then not below ε). With an error budget the light ε is +∞
        // and the budget decides.
        let weight = wc / i;
        if weight < self.light_epsilon {
            if self.target != 0.0 {
                return self.light_fits(wc, i, acc);
            }
            acc.counters.cut_by_epsilon += 1;
            acc.counters.cut_weight += f64::from(weight);
            acc.charge(f64::from(wc));
            return true;
        }
        false
    }

    /// With an error budget: whether a light that could add `wc` (max_c(w·c)), of intensity
    /// `i` (largest channel), fits in what is left of the target; then it is cut and charged.
    #[inline]
    fn light_fits<B: Breakdown>(&self, wc: f32, i: f32, acc: &mut Acc<B>) -> bool {
        // wc is finite or +∞ (then it never fits).
        let loss = f64::from(wc);
        if self.budget_allows(acc, loss, wc / i < self.settings.light_epsilon) {
            acc.counters.cut_by_epsilon += 1;
            acc.counters.cut_weight += f64::from(wc / i);
            acc.charge(loss);
            return true;
        }
        false
    }

    /// Counts a light the shader cut unshaded (its `light_color_above`) as cut by the
    /// light ε, with the light ε as its weight: its weight is below that, by the shader's
    /// promise, so the bound on what cutting loses still holds.
    #[cold]
    pub(super) fn light_cut_unshaded<B: Breakdown>(&self, s: &LightSample, acc: &mut Acc<B>) {
        acc.counters.cut_by_epsilon += 1;
        acc.counters.cut_weight += f64::from(self.settings.light_epsilon);
        acc.charge(f64::from(self.settings.light_epsilon) * f64::from(s.intensity.max_channel()));
    }

    /// The transmittance toward the light of sample `s` from the hit of frame `f`, or `None`
    /// when nothing gets through (an opaque occluder), the query failed (the failure kept in
    /// `acc`) or the gate refused the ray (`gate`, with the path weight and the light's
    /// unshadowed color): the shadow ray leaves from the offset origin on the light's side and
    /// stops just short of a point light.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn shadow<S: Scene + ?Sized, B: Breakdown, G: Gate>(
        &self,
        ctx: &Ctx<'_, S>,
        f: &Frame,
        node: &Node,
        origins: &mut Origins,
        s: &LightSample,
        acc: &mut Acc<B>,
        (gate, w, c): (&mut G, Rgb, Rgb),
    ) -> Option<Rgb> {
        let near = f.ng.dot(s.l) >= 0.0;
        let origin = origins.get(f, near);
        let t_max = if s.distance.is_finite() {
            (s.distance - (origin - f.p).dot(s.l)) * (1.0 - SHADOW_EPSILON)
        } else {
            f32::INFINITY
        };
        // A light closer to the surface than the offset origin (a large fixed offset, a light
        // on the surface) has nothing in between that the offset does not skip: it is visible,
        // with no query (and no ray with a negative t_max reaches the host).
        if !(t_max > 0.0) {
            return Some(Rgb::WHITE);
        }
        if !G::OPEN && !gate.admit(w, c, s, acc) {
            return None;
        }
        acc.counters.shadow += 1;
        let shadow = Ray::shadow(origin, s.l, t_max, node.depth);
        match ctx
            .scene
            .occlusion(&shadow, self.settings.offset)
            .and_then(check_transmittance)
        {
            Ok(vis) if vis.is_black() => None,
            Ok(vis) => Some(vis),
            Err(p) => {
                acc.fail(p, RayKind::Shadow, node.depth);
                None
            }
        }
    }
}

/// The bits of +∞, the largest a contribution's bits can be.
const INFINITE_BITS: u32 = 0x7f80_0000;

/// What a light could add at a hit, max_c(w·c) for the path weight `w` and its unshadowed
/// color `c`, as the bits of the f32 (non-negative floats order as their bits; a NaN, from
/// 0 · ∞, ranks as +∞), and its weight max_c(w·c) / max_c(I) (the light ε's; a NaN, from an
/// infinite intensity, counts as +∞).
#[inline]
fn contribution(w: Rgb, c: Rgb, s: &LightSample) -> (u32, f32) {
    let wc = (w * c).max_channel();
    let wc = if wc.is_nan() { f32::INFINITY } else { wc };
    let weight = wc / s.intensity.max_channel();
    let weight = if weight.is_nan() {
        f32::INFINITY
    } else {
        weight
    };
    (wc.to_bits() & 0x7fff_ffff, weight)
}

/// Whether a light that would get a shadow ray gets it: asked by the light loops just before
/// the ray is cast. A type parameter, so the unrationed loop compiles with no gate in it.
pub(super) trait Gate {
    /// Every ray passes (and [`Gate::admit`] is never called).
    const OPEN: bool = false;
    /// Whether the light of sample `s`, with unshadowed color `c` at a hit of path weight `w`,
    /// casts its shadow ray (counting what is cut into `acc`).
    fn admit<B: Breakdown>(&mut self, w: Rgb, c: Rgb, s: &LightSample, acc: &mut Acc<B>) -> bool;
}

/// No budget to keep: every light casts.
pub(super) struct Open;

impl Gate for Open {
    const OPEN: bool = true;
    #[inline(always)]
    fn admit<B: Breakdown>(&mut self, _: Rgb, _: Rgb, _: &LightSample, _: &mut Acc<B>) -> bool {
        true
    }
}

/// Counts the lights whose contribution's bits are at least `at`, and casts nothing.
struct Survey {
    at: u32,
    count: u64,
}

impl Gate for Survey {
    #[inline]
    fn admit<B: Breakdown>(&mut self, w: Rgb, c: Rgb, s: &LightSample, _: &mut Acc<B>) -> bool {
        self.count += u64::from(contribution(w, c, s).0 >= self.at);
        false
    }
}

/// Casts the lights whose contribution's bits are above `at`, and the first `ties` of those
/// at it; cuts the others by the budget.
struct Ration {
    at: u32,
    ties: u64,
    /// Shadow rays still affordable.
    left: u64,
}

impl Ration {
    /// Casts none.
    const NONE: Self = Self {
        at: u32::MAX,
        ties: 0,
        left: 0,
    };
    /// Casts all.
    const ALL: Self = Self {
        at: 0,
        ties: u64::MAX,
        left: u64::MAX,
    };
}

impl Gate for Ration {
    #[inline]
    fn admit<B: Breakdown>(&mut self, w: Rgb, c: Rgb, s: &LightSample, acc: &mut Acc<B>) -> bool {
        let (bits, weight) = contribution(w, c, s);
        if self.left > 0 {
            if bits > self.at {
                self.left -= 1;
                return true;
            }
            if bits == self.at && self.ties > 0 {
                self.ties -= 1;
                self.left -= 1;
                return true;
            }
        }
        acc.counters.cut_by_budget += 1;
        acc.counters.cut_weight += f64::from(weight);
        acc.charge(f64::from(f32::from_bits(bits)));
        false
    }
}
