//! One node of the tree: the hit, its frame and offset origins, and its children.

use super::*;

/// What stays the same for every node of one primary ray's tree.
pub(super) struct Ctx<'s, S: ?Sized> {
    pub(super) scene: &'s S,
    /// The scene's ambient light, checked once per primary ray.
    pub(super) ambient: Rgb,
    /// Whether a transmitted branch can split into bands at all: bands are on and some
    /// material of the scene is dispersive (decided once per primary ray).
    pub(super) dispersive: bool,
    /// Whether every node of this tree can afford a shadow ray per light however the tree
    /// grows (decided once per primary ray, from [`Tracer::unrationed`]): then no node checks.
    pub(super) unrationed: bool,
}

/// The shading frame at a hit: normals facing the viewer and the two indices.
pub(super) struct Frame {
    pub(super) g: ShadingGeometry,
    /// The unit geometric normal on the viewer's side.
    pub(super) ng: Vec3,
    /// Whether the ray enters the surface (hits its outside).
    pub(super) entering: bool,
    pub(super) p: Vec3,
    pub(super) error: f32,
    /// The hit's material index (for what the table prepared about it).
    pub(super) material: u32,
}

/// The two offset origins of a hit, each computed the first time a ray needs it and then
/// shared: the viewer's side (shadow rays toward lights there, the reflected ray) and the far
/// side (shadow rays toward lights seen through the surface, the transmitted ray).
pub(super) struct Origins {
    pub(super) offset: Offset,
    pub(super) near: Option<Vec3>,
    pub(super) far: Option<Vec3>,
}

impl Origins {
    #[inline]
    pub(super) fn new(offset: Offset) -> Self {
        Self {
            offset,
            near: None,
            far: None,
        }
    }

    /// The origin of a ray leaving `f` on the viewer's side (`near`) or the far side.
    #[inline(always)]
    pub(super) fn get(&mut self, f: &Frame, near: bool) -> Vec3 {
        let slot = if near { &mut self.near } else { &mut self.far };
        if let Some(o) = *slot {
            return o;
        }
        let o = self
            .offset
            .apply(f.p, if near { f.ng } else { -f.ng }, f.error);
        *slot = Some(o);
        o
    }
}

impl<Sh: Shader> Tracer<Sh> {
    /// One node: the ray's closest hit, then the shading frame, direct light, and the reflected
    /// and transmitted children.
    pub(super) fn trace_node<S: Scene + ?Sized, B: Breakdown, R: Recorder>(
        &self,
        ctx: &Ctx<'_, S>,
        node: &Node,
        acc: &mut Acc<B>,
        rec: &mut R,
    ) {
        let id = self.enter(node, acc, rec);
        let ray = &node.ray;

        // The hit stays where the scene returned it (checked in place, not moved into a
        // tuple).
        let mut answer = ctx.scene.intersect(ray);
        let material = match &mut answer {
            None => None,
            Some(h) => match check_hit_in_place(h, ray, ctx.scene.materials()) {
                Ok(m) => Some(m),
                Err(p) => {
                    acc.fail(p, node.kind, node.depth);
                    None
                }
            },
        };
        let (Some(hit), Some(material)) = (&answer, material) else {
            self.miss(ctx, node, id, acc, rec);
            return;
        };
        acc.counters.nodes += 1;
        if B::FIRST && node.kind == RayKind::Primary {
            acc.first = Some(FirstHit {
                t: hit.t,
                point: hit.point,
                normal: hit.shading_normal,
                material: hit.material,
            });
        }

        // Attenuation along the segment that ends here.
        let w = if node.clear() {
            node.weight
        } else {
            node.weight.filtered(node.segment_attenuation(hit.t))
        };

        // The material at this point: the table's, or (with a per-hit diffuse color) a copy on
        // the stack with its Fdr replaced.
        let mut overridden;
        let m = match hit.diffuse {
            None => material,
            Some(fdr) => {
                // One block copy and a store (a struct update copies field by field).
                overridden = *material;
                overridden.fdr = fdr;
                &overridden
            }
        };
        let f = self.frame(hit, m, node);
        let mut origins = Origins::new(self.settings.offset);
        let mut local = Terms::default();
        let lc = self.direct_light(ctx, m, &f, node, w, &mut origins, &mut local, acc);
        let lcw = lc.mul_nn(w);
        acc.color = acc.color.add_nn(lcw);
        if B::ON {
            acc.breakdown.local(node.branch, &local.scaled(w), lcw);
        }
        if R::ENABLED {
            rec.update(id, |t| {
                t.outcome = Outcome::Hit;
                t.point = Some(f.p);
                t.distance = hit.t;
                t.weight = w;
                t.local = local;
            });
        }
        self.children(ctx, m, &f, node, w, &mut origins, id, acc, rec);
    }

    /// A node's start: its ray counted by kind, its depth in `deepest`, and (when recording)
    /// its record, whose id is returned (0 when not recording).
    #[inline(always)]
    fn enter<B: Breakdown, R: Recorder>(
        &self,
        node: &Node,
        acc: &mut Acc<B>,
        rec: &mut R,
    ) -> usize {
        let c = &mut *acc.counters;
        match node.kind {
            RayKind::Primary => c.primary += 1,
            RayKind::Reflection => c.reflection += 1,
            RayKind::Transmission | RayKind::Shadow => c.transmission += 1,
        }
        c.deepest = c.deepest.max(node.depth);
        if !R::ENABLED {
            return 0;
        }
        let ray = &node.ray;
        rec.push(
            node.parent,
            TreeNode {
                wavelength: node.wavelength,
                ..TreeNode::new(
                    node.kind,
                    node.depth,
                    node.weight,
                    ray.origin,
                    ray.direction,
                )
            },
        )
    }

    /// A ray that hit nothing (or whose hit was refused): the background along its direction,
    /// attenuated over the unbounded segment, as a leaf. A transmitted ray that misses while
    /// inside a medium counts in [`Counters::missed_inside`].
    #[inline(always)]
    fn miss<S: Scene + ?Sized, B: Breakdown, R: Recorder>(
        &self,
        ctx: &Ctx<'_, S>,
        node: &Node,
        id: usize,
        acc: &mut Acc<B>,
        rec: &mut R,
    ) {
        if node.kind == RayKind::Transmission && node.media.below.is_some() {
            // Inside a medium nothing can be missed: the host skipped an exit hit.
            acc.counters.missed_inside += 1;
        }
        let b = self.background(ctx, node.ray.direction, node, acc);
        let l = if node.clear() {
            b
        } else {
            b.filtered(node.segment_attenuation(f32::INFINITY))
        };
        acc.add_leaf(node.kind, node.branch, node.weight.mul_nn(l));
        if R::ENABLED {
            rec.update(id, |n| {
                n.outcome = Outcome::Miss;
                n.returned = l;
            });
        }
    }

    /// The shading frame: normals on the viewer's side (a shading normal facing away from the
    /// viewer is bent toward it), and the indices on the viewer's and the far side. A ray in
    /// the surface's tangent plane (D·Ng = 0) arrives from the outside, as it must on a closed
    /// convex surface: its color is the limit of the rays that enter.
    #[inline]
    pub(super) fn frame(&self, hit: &Hit, m: &Material, node: &Node) -> Frame {
        let v = -node.ray.direction;
        let entering = hit.geometric_normal.dot(node.ray.direction) <= 0.0;
        let ng = if entering {
            hit.geometric_normal
        } else {
            -hit.geometric_normal
        };
        let mut n = if entering {
            hit.shading_normal
        } else {
            -hit.shading_normal
        };
        if !(n.dot(v) > 0.0) {
            // An interpolated normal facing away from the viewer (near a mesh's silhouette):
            // bend it toward the viewer just past the horizon, continuous with the normals
            // that face the viewer, rather than black facets or a jump to the flat normal.
            n = keep_on_viewer_side(n, v).unwrap_or(ng);
        }
        let (eta_v, eta_t) = indices(m, entering, node.media, node.wavelength);
        Frame {
            g: ShadingGeometry { n, v, eta_v, eta_t },
            ng,
            entering,
            p: hit.point,
            error: hit.error,
            material: hit.material,
        }
    }

    /// The reflected child (mirrored about the shading normal, or the geometric one when that
    /// would send it below the surface) and the transmitted child (refracted, with the media
    /// list updated), each traced unless its weight is zero.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn children<S: Scene + ?Sized, B: Breakdown, R: Recorder>(
        &self,
        ctx: &Ctx<'_, S>,
        m: &Material,
        f: &Frame,
        node: &Node,
        w: Rgb,
        origins: &mut Origins,
        id: usize,
        acc: &mut Acc<B>,
        rec: &mut R,
    ) {
        let lobes = self.shader.lobes(m);
        let transmits = lobes.transmits;
        if lobes.diffuse_only() {
            return;
        }
        let g = &f.g;
        let (v, n, ng) = (g.v, g.n, f.ng);
        let depth = node.depth + 1;
        let child_branch = |b: Branch| {
            if node.branch == Branch::Root {
                b
            } else {
                node.branch
            }
        };
        let splits = transmits && Self::splits(ctx, m, f, node);
        // At a split the reflected ray carries each band's reflectance (a band's share under
        // total internal reflection included) weighted by the band, so the split neither makes
        // nor loses energy where the bands and the RGB index disagree about TIR; the RGB
        // weights are then not needed.
        let weights = if splits {
            RayWeights {
                reflection: self.band_reflection(m, f, node),
                ..RayWeights::default()
            }
        } else {
            self.shader.ray_weights(m, g)
        };
        let wr = weights.reflection;
        if !wr.is_black() {
            let mut r = reflect(v, n);
            if !(r.dot(ng) > 0.0) {
                // A shading normal sent R below the surface: mirror about the geometric one.
                r = reflect(v, ng);
            }
            let child = Node {
                ray: Ray::child(origins.get(f, true), r, RayKind::Reflection, depth),
                kind: RayKind::Reflection,
                depth,
                weight: w.mul_nn(wr),
                extra: if f.entering && !m.tr.is_none() {
                    Some(m.tr)
                } else {
                    None
                },
                media: node.media,
                branch: child_branch(Branch::Reflected),
                parent: Some(id),
                wavelength: node.wavelength,
            };
            self.spawn(ctx, &child, acc, rec);
        }
        if splits {
            let b = child_branch(Branch::Transmitted);
            self.split(ctx, m, f, node, w, origins, (id, b), acc, rec);
            return;
        }
        let wt = weights.transmission;
        if !wt.is_black()
            && let Some(t) = below_surface(weights.refracted, g, ng)
        {
            let mut entered = None;
            let media = node.media.beyond(
                f.entering,
                || inside(m, ctx.scene.materials(), f.material),
                &mut entered,
            );
            let child = Node {
                ray: Ray::child(origins.get(f, false), t, RayKind::Transmission, depth),
                kind: RayKind::Transmission,
                depth,
                weight: w.mul_nn(wt),
                extra: None,
                media,
                branch: child_branch(Branch::Transmitted),
                parent: Some(id),
                wavelength: node.wavelength,
            };
            self.spawn(ctx, &child, acc, rec);
        }
    }

    /// Traces `child` unless the depth limit or ε cuts it.
    pub(super) fn spawn<S: Scene + ?Sized, B: Breakdown, R: Recorder>(
        &self,
        ctx: &Ctx<'_, S>,
        child: &Node,
        acc: &mut Acc<B>,
        rec: &mut R,
    ) {
        let wmax = child.weight.max_channel();
        if !(wmax > 0.0) {
            return;
        }
        let outcome = if child.depth > self.settings.max_depth {
            acc.counters.cut_by_depth += 1;
            Outcome::CutByDepth
        } else if wmax < self.epsilon
            && (self.target == 0.0 || self.branch_fits(wmax, child.depth, acc))
        {
            acc.counters.cut_by_epsilon += 1;
            Outcome::CutByEpsilon
        } else if self.settings.ray_budget != 0
            && acc.counters.rays() - acc.base >= u64::from(self.settings.ray_budget)
        {
            acc.counters.cut_by_budget += 1;
            Outcome::CutByBudget
        } else {
            self.trace_node(ctx, child, acc, rec);
            return;
        };
        acc.counters.cut_weight += f64::from(wmax);
        acc.charge(branch_loss(wmax, child.depth, acc.levels));
        let b = self.bottom(ctx, child, acc);
        if self.codes == 0.0 {
            acc.add_leaf(child.kind, child.branch, child.weight.mul_nn(b));
        } else {
            acc.defer_leaf(child.kind, child.branch, child.weight.mul_nn(b));
        }
        if R::ENABLED {
            let mut t = TreeNode::new(
                child.kind,
                child.depth,
                child.weight,
                child.ray.origin,
                child.ray.direction,
            );
            t.outcome = outcome;
            t.returned = b;
            t.wavelength = child.wavelength;
            rec.push(child.parent, t);
        }
    }
}

/// What a branch of weight `wmax` (largest channel) cut at `depth` could have lost: its
/// weight times the radiance bound there.
#[inline(always)]
fn branch_loss(wmax: f32, depth: u32, levels: &[f32; crate::bound::DEPTHS]) -> f64 {
    let l = levels[(depth as usize).min(crate::bound::DEPTHS - 1)];
    f64::from(wmax) * f64::from(l)
}

impl<Sh: Shader> Tracer<Sh> {
    /// Whether the error budget can pay for cutting a branch of weight `wmax` at `depth`:
    /// what it could lose fits in what is left of the target.
    #[inline]
    fn branch_fits<B: Breakdown>(&self, wmax: f32, depth: u32, acc: &Acc<B>) -> bool {
        let loss = branch_loss(wmax, depth, acc.levels);
        self.budget_allows(acc, loss, wmax < self.settings.epsilon)
    }
}

/// One ray of the tree, with what it inherits from its path.
pub(super) struct Node<'m> {
    pub(super) ray: Ray,
    pub(super) kind: RayKind,
    pub(super) depth: u32,
    pub(super) weight: Rgb,
    /// The parent material's Tr for a reflected segment off its outside (`None` when it is the
    /// identity).
    pub(super) extra: Option<Attenuation>,
    pub(super) media: &'m Media<'m>,
    pub(super) branch: Branch,
    pub(super) parent: Option<usize>,
    /// The band's centroid wavelength (nm) below a dispersive split; `None` in RGB.
    pub(super) wavelength: Option<f32>,
}

/// The transmitted direction `t` (refracted about the shading normal of `g`), or, when a
/// shading normal refracted the ray back out on the viewer's side of the geometric surface
/// (normal `ng`), where it would start below its own offset origin, the ray refracted about
/// the geometric normal instead (`None` if that is total internal reflection).
#[inline]
pub(super) fn below_surface(t: Option<Vec3>, g: &ShadingGeometry, ng: Vec3) -> Option<Vec3> {
    let t = t?;
    if t.dot(ng) < 0.0 {
        Some(t)
    } else {
        refract(g.v, ng, g.eta_v, g.eta_t)
    }
}

impl Node<'_> {
    /// Whether this ray's segment attenuates nothing at any distance (a clear medium and no
    /// parent's Tr): then the tracer skips [`Node::segment_attenuation`] altogether.
    #[inline]
    pub(super) fn clear(&self) -> bool {
        self.media.top.clear && self.extra.is_none()
    }

    /// The attenuation of this ray's segment over distance `d`: the medium it travels through,
    /// and the parent's Tr for a reflection off its outside.
    #[inline]
    pub(super) fn segment_attenuation(&self, d: f32) -> Rgb {
        let top = &self.media.top;
        let a = if top.clear {
            Rgb::WHITE
        } else {
            top.attenuation(d)
        };
        match &self.extra {
            Some(extra) => a.filtered(extra.eval(d)),
            None => a,
        }
    }
}
