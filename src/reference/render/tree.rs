//! The reference tree: Whitted's tree in f64 with no ε, the media list and the bands.

use super::*;

/// A medium a reference ray is inside.
#[derive(Clone, Copy)]
pub(super) struct Medium64 {
    /// The RGB index.
    pub(super) ior: f64,
    /// The index as a function of wavelength (the entered material's; the outside has none).
    pub(super) dispersion: Dispersion64,
    pub(super) attenuation: Attenuation64,
}

impl Medium64 {
    /// The index at `wavelength` (nm), or the RGB index for an RGB ray.
    pub(super) fn ior_at(&self, wavelength: Option<f64>) -> f64 {
        self.dispersion.index_or(wavelength, self.ior)
    }
}

/// The media a reference ray is inside, innermost first, linked through the stack frames as
/// in the f32 tracer: entering pushes a new head, leaving takes the parent's tail, and the
/// outside medium stays when a ray leaves a surface it never entered.
#[derive(Clone, Copy)]
pub(super) struct Media64<'a> {
    pub(super) top: Medium64,
    pub(super) below: Option<&'a Media64<'a>>,
}

impl<'a> Media64<'a> {
    pub(super) fn top(&self) -> &Medium64 {
        &self.top
    }
    pub(super) fn below_top(&self) -> &Medium64 {
        self.below.map_or(&self.top, |b| &b.top)
    }
    pub(super) fn pushed(&'a self, m: Medium64) -> Self {
        Self {
            top: m,
            below: Some(self),
        }
    }
    pub(super) fn popped(&'a self) -> &'a Self {
        self.below.unwrap_or(self)
    }
}

/// The reference renderer: a scene, a camera, the depth limit and the wavelength bands.
///
/// # Dispersion
///
/// A ray is RGB (no wavelength) until it *splits*: at a hit of an RGB ray, with
/// [`Reference::bands`] not empty, where the material is dispersive or the medium beyond the
/// surface (the one a leaving ray enters) is. At a split node the reflected ray stays one RGB
/// ray weighted by Σ_k (band weight) × (the reflected weight at band k's indices, its share
/// under total internal reflection included); the transmitted branch becomes one child per band, each
/// refracted with the two sides' indices at the band's centroid wavelength (a medium without
/// dispersion keeps its constant index), of weight kst·Fst at those indices times the band's
/// RGB weight, none for a band under total internal reflection; a light beyond the surface
/// (N·L < 0, N facing the viewer) gives Σ_k (band weight) × (the transmitted highlight at
/// band k's indices); lights on the viewer's side and the ambient term are as without
/// dispersion. Below a split every node evaluates every index (the material's and the media's)
/// at its ray's wavelength, for Fresnel, refraction and both highlights, and never splits
/// again; its children keep the wavelength. Shadow rays are not refracted and filter with the
/// RGB index. A scene without a dispersive material traces exactly the tree it traces with no
/// bands.
#[derive(Clone, Debug)]
pub struct Reference {
    /// The scene in f64.
    pub scene: Scene64,
    /// The camera in f64.
    pub camera: Camera64,
    /// The deepest level traced (primary ray = 0).
    pub max_depth: u32,
    /// The bands a transmitted ray splits into at a dispersive interface (see
    /// [`crate::spectral`] and the rules above); empty turns dispersion off.
    /// [`Reference::new`] uses [`band_table`]`(`[`DEFAULT_BANDS`]`)`, [`Reference::with_bands`]
    /// another count. Any table may be set here; only one that
    /// tiles 380–780 nm with weights summing to (1, 1, 1) keeps white light white.
    pub bands: Vec<Band64>,
}

impl Reference {
    /// Returns the reference for an f32 scene and camera: exact Fresnel, depth
    /// [`REFERENCE_DEPTH`], [`DEFAULT_BANDS`] wavelength bands.
    #[must_use]
    pub fn new(scene: &ListScene, camera: &Camera) -> Self {
        Self {
            scene: Scene64::from_list(scene, true),
            camera: Camera64::from_f32(camera),
            max_depth: REFERENCE_DEPTH,
            bands: band_table(DEFAULT_BANDS),
        }
    }

    /// Returns the reference with `k` wavelength bands ([`band_table`]`(k)`); 0 turns
    /// dispersion off: every material refracts with its RGB `ior`. Unlike the f32 tracer's
    /// [`Settings::bands`](crate::Settings::bands), `k` has no upper limit.
    #[must_use]
    pub fn with_bands(self, k: u32) -> Self {
        Self {
            bands: band_table(k),
            ..self
        }
    }

    /// Returns the radiance of the ray from `origin` in unit `direction`, adding what it cast
    /// to `counters` (primary, shadow, reflected and transmitted rays, each band's child
    /// counted as one transmitted ray; nodes; the branches the depth limit cut and their
    /// summed weight).
    #[must_use]
    pub fn trace(&self, origin: DVec3, direction: DVec3, counters: &mut Counters) -> Rgb64 {
        let media = Media64 {
            top: Medium64 {
                ior: OUTSIDE_IOR,
                dispersion: Dispersion64::None,
                attenuation: Attenuation64::None,
            },
            below: None,
        };
        counters.primary += 1;
        let ray = Ray64 {
            origin,
            direction,
            t_max: f64::INFINITY,
        };
        self.radiance(&ray, 0, Attenuation64::None, &media, None, counters)
    }

    /// Returns the mean color of pixel (`px`, `py`) of a `width` × `height` image over the
    /// sample pattern of [`crate::render::render_pixel`] (each sample weighted by its cell's
    /// area, in f64), adding the rays cast to `counters`.
    #[must_use]
    pub fn render_pixel(
        &self,
        (px, py): (u32, u32),
        (width, height): (u32, u32),
        samples: Samples,
        counters: &mut Counters,
    ) -> Rgb64 {
        let rows = samples.rows();
        let mut sum = Rgb64::BLACK;
        for j in 0..rows {
            let k = samples.row_len(j);
            let inv = 1.0 / (f64::from(rows) * f64::from(k));
            for i in 0..k {
                // The same positions as render_pixel computes in f32 (exact in both).
                let x = f64::from(px as f32 + (i as f32 + 0.5) / k as f32);
                let y = f64::from(py as f32 + (j as f32 + 0.5) / rows as f32);
                let (o, d) = self.camera.ray(x, y, width, height);
                sum += self.trace(o, d, counters) * inv;
            }
        }
        sum
    }

    /// The radiance arriving along `ray`, attenuated over the segment by the medium it crosses
    /// and by `extra` (the parent's Tr for a reflected segment off its outside). `wavelength`
    /// is `None` for an RGB ray, the band's centroid (nm) below a split.
    pub(super) fn radiance(
        &self,
        ray: &Ray64,
        depth: u32,
        extra: Attenuation64,
        media: &Media64<'_>,
        wavelength: Option<f64>,
        c: &mut Counters,
    ) -> Rgb64 {
        c.deepest = c.deepest.max(depth);
        let Some(hit) = self.scene.intersect(ray) else {
            return self.scene.sky.eval(ray.direction)
                * media.top().attenuation.eval(f64::INFINITY)
                * extra.eval(f64::INFINITY);
        };
        c.nodes += 1;
        let segment = media.top().attenuation.eval(hit.t) * extra.eval(hit.t);
        let node = Node::new(ray, hit, depth, media, wavelength, !self.bands.is_empty());

        let mut color = ambient(node.hit.material, self.scene.ambient);
        for light in &self.scene.lights {
            if let Some(lit) = self.light_contribution(&node, light, c) {
                color += lit;
            }
        }
        let wr = self.reflected_weight(&node);
        if depth >= self.max_depth {
            self.count_cut(&node, wr, c);
            return color * segment;
        }
        if wr.max_channel() > 0.0 {
            color += wr * self.reflected_child(&node, c);
        }
        self.add_transmitted(&node, &mut color, c);
        color * segment
    }

    /// Σ over the bands of `f`(n facing the viewer, viewer's index, far index at the band's
    /// centroid) × the band's weight, summed in band order.
    fn band_sum(&self, node: &Node<'_>, f: impl Fn(DVec3, f64, f64) -> Rgb64) -> Rgb64 {
        let mut sum = Rgb64::BLACK;
        for band in &self.bands {
            let (nb, ev, et) = node.sides(Some(band.wavelength));
            sum += f(nb, ev, et) * band.weight;
        }
        sum
    }

    /// One light's highlights and diffuse term at the node, its shadow ray (counted in `c`)
    /// filtering it; `None` for a point light at the hit point itself.
    fn light_contribution(
        &self,
        node: &Node<'_>,
        light: &Light64,
        c: &mut Counters,
    ) -> Option<Rgb64> {
        let hit = &node.hit;
        let (m, p, v) = (hit.material, hit.point, node.v);
        let (l, distance, il) = match *light {
            Light64::Point {
                position,
                intensity,
                inverse_square,
            } => {
                let d = position - p;
                let r = d.length();
                if !(r > 0.0) {
                    return None;
                }
                let il = if inverse_square {
                    intensity * (1.0 / (r * r))
                } else {
                    intensity
                };
                (d / r, r, il)
            }
            Light64::Directional {
                direction,
                intensity,
            } => (direction, f64::INFINITY, intensity),
        };
        let side = if hit.normal.dot(l) >= 0.0 {
            hit.normal
        } else {
            -hit.normal
        };
        let origin = offset(p, side, hit.error);
        let t_max = if distance.is_finite() {
            (distance - (origin - p).dot(l)) * (1.0 - f64::from(SHADOW_EPSILON))
        } else {
            f64::INFINITY
        };
        c.shadow += 1;
        let vis = self.scene.occlusion(&Ray64 {
            origin,
            direction: l,
            t_max,
        });
        let lt = light_terms(m, node.n, v, node.eta_v, node.eta_t, l, il * vis);
        let transmitted = if node.split && node.n.dot(l) < 0.0 {
            // The light seen through the surface, band by band.
            self.band_sum(node, |nb, ev, et| {
                light_terms(m, nb, v, ev, et, l, il * vis).specular_transmission
            })
        } else {
            lt.specular_transmission
        };
        Some(lt.specular_reflection + transmitted + lt.diffuse)
    }

    /// The weight of the reflected ray. At a split it carries each band's reflectance (its
    /// TIR share included) weighted by the band, so the split keeps energy where bands and
    /// the RGB index disagree about total internal reflection.
    fn reflected_weight(&self, node: &Node<'_>) -> Rgb64 {
        let m = node.hit.material;
        if node.split {
            self.band_sum(node, |nb, ev, et| reflection_weight(m, nb, node.v, ev, et))
        } else {
            reflection_weight(m, node.n, node.v, node.eta_v, node.eta_t)
        }
    }

    /// Counts in `c` what the depth limit leaves out at the node, as the f32 tracer does (a
    /// split's transmitted share is its bands' weights summed).
    fn count_cut(&self, node: &Node<'_>, wr: Rgb64, c: &mut Counters) {
        let m = node.hit.material;
        let wt = if node.split {
            self.band_sum(node, |nb, ev, et| {
                transmission_weight(m, nb, node.v, ev, et)
            })
        } else {
            transmission_weight(m, node.n, node.v, node.eta_v, node.eta_t)
        };
        let cut = wr.max_channel() + wt.max_channel();
        if cut > 0.0 {
            c.cut_by_depth += 1;
            c.cut_weight += cut;
        }
    }

    /// The radiance of the mirror ray off the node (unweighted), attenuated by the
    /// material's Tr when it leaves the outside.
    fn reflected_child(&self, node: &Node<'_>, c: &mut Counters) -> Rgb64 {
        c.reflection += 1;
        let hit = &node.hit;
        let r = Ray64 {
            origin: offset(hit.point, node.n, hit.error),
            direction: reflect(node.v, node.n),
            t_max: f64::INFINITY,
        };
        let tr = if node.entering {
            hit.material.tr
        } else {
            Attenuation64::None
        };
        self.radiance(&r, node.depth + 1, tr, node.media, node.wavelength, c)
    }

    /// Adds to `color` the weighted radiance transmitted through the node: one refracted
    /// child, or at a split one per band (none for a band under total internal reflection),
    /// each added in turn.
    fn add_transmitted(&self, node: &Node<'_>, color: &mut Rgb64, c: &mut Counters) {
        let (m, v) = (node.hit.material, node.v);
        if node.split {
            for band in &self.bands {
                let l = Some(band.wavelength);
                let (nb, ev, et) = node.sides(l);
                let w = transmission_weight(m, nb, v, ev, et) * band.weight;
                if w.max_channel() > 0.0
                    && let Some(t) = refract(v, nb, ev, et)
                {
                    *color += w * self.transmitted_child(node, nb, t, l, c);
                }
            }
        } else {
            let (n, eta_v, eta_t) = (node.n, node.eta_v, node.eta_t);
            let wt = transmission_weight(m, n, v, eta_v, eta_t);
            if wt.max_channel() > 0.0
                && let Some(t) = refract(v, n, eta_v, eta_t)
            {
                *color += wt * self.transmitted_child(node, n, t, node.wavelength, c);
            }
        }
    }

    /// The radiance (unweighted) of the ray refracted into direction `t` through the side of
    /// the node opposite `n`, at wavelength `l`: entering pushes the material's medium,
    /// leaving pops the ray's.
    fn transmitted_child(
        &self,
        node: &Node<'_>,
        n: DVec3,
        t: DVec3,
        l: Option<f64>,
        c: &mut Counters,
    ) -> Rgb64 {
        c.transmission += 1;
        let (m, hit) = (node.hit.material, &node.hit);
        let entered;
        let inner = if node.entering {
            entered = node.media.pushed(Medium64 {
                ior: m.ior,
                dispersion: m.dispersion,
                attenuation: m.tt,
            });
            &entered
        } else {
            node.media.popped()
        };
        let r = Ray64 {
            origin: offset(hit.point, -n, hit.error),
            direction: t,
            t_max: f64::INFINITY,
        };
        self.radiance(&r, node.depth + 1, Attenuation64::None, inner, l, c)
    }
}

/// What the shading of one hit needs beside the scene: the hit, the view direction, the
/// sides and indices, and whether its transmitted ray splits into bands.
struct Node<'a> {
    hit: Hit64<'a>,
    /// The hit's level in the tree (primary ray = 0).
    depth: u32,
    /// The media the ray arrived in.
    media: &'a Media64<'a>,
    /// Unit direction toward the viewer (the ray's, reversed).
    v: DVec3,
    /// Whether the ray arrives from the surface's outside.
    entering: bool,
    /// The medium on the surface's outside.
    outer: Medium64,
    /// `None` for an RGB ray, the band's centroid (nm) below a split.
    wavelength: Option<f64>,
    /// Whether the transmitted ray splits into bands here (an RGB ray at a dispersive
    /// interface, with bands).
    split: bool,
    /// The normal facing the viewer, at the ray's wavelength.
    n: DVec3,
    /// The viewer's index, at the ray's wavelength.
    eta_v: f64,
    /// The far side's index, at the ray's wavelength.
    eta_t: f64,
}

impl<'a> Node<'a> {
    /// The node of `hit` for `ray` at `depth` inside `media`; `bands` says whether the
    /// renderer has wavelength bands to split into.
    fn new(
        ray: &Ray64,
        hit: Hit64<'a>,
        depth: u32,
        media: &'a Media64<'a>,
        wavelength: Option<f64>,
        bands: bool,
    ) -> Self {
        let m = hit.material;
        let v = -ray.direction;
        // A ray in the tangent plane arrives from the outside (as in the tracer).
        let entering = hit.normal.dot(ray.direction) <= 0.0;
        // The medium on the surface's outside: the ray's own when entering, the one it goes
        // back into when leaving.
        let outer = if entering {
            *media.top()
        } else {
            *media.below_top()
        };
        let split = wavelength.is_none()
            && bands
            && (m.dispersion.is_dispersive() || (!entering && outer.dispersion.is_dispersive()));
        let (n, eta_v, eta_t) = facing(
            v,
            hit.normal,
            outer.ior_at(wavelength),
            m.ior_at(wavelength),
        );
        Self {
            hit,
            depth,
            media,
            v,
            entering,
            outer,
            wavelength,
            split,
            n,
            eta_v,
            eta_t,
        }
    }

    /// (n facing the viewer, viewer's index, far index) at `wavelength`.
    fn sides(&self, wavelength: Option<f64>) -> (DVec3, f64, f64) {
        facing(
            self.v,
            self.hit.normal,
            self.outer.ior_at(wavelength),
            self.hit.material.ior_at(wavelength),
        )
    }
}
