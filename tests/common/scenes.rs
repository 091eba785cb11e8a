//! Scenes and helpers the tree's test files share: spheres, a lit floor, light tables, a
//! color's bits, a scene's geometry with the default occlusion walk, and [`scene_data_of`] for
//! hosts around another scene.

use hall::shapes::{ListScene, Plane, Shape, Sky, Sphere, Surface};
use hall::{Light, Lights, Material, Materials, Rgb, Scene, Vec3};

/// The four `Scene` methods a host around another scene passes through unchanged
/// (`materials`, `lights`, `ambient` and `background`), answered by the field `$f` of `self`
/// (a name or a tuple index; a scene or a reference to one), in an `impl Scene` block:
/// `impl Scene for Host { fn intersect(..) -> .. { .. } scene_data_of!(scene); }`, with
/// `hall::Scene` in scope.
macro_rules! scene_data_of {
    ($f:tt) => {
        fn materials(&self) -> &hall::Materials {
            self.$f.materials()
        }
        fn lights(&self) -> &hall::Lights {
            self.$f.lights()
        }
        fn ambient(&self) -> hall::Rgb {
            self.$f.ambient()
        }
        fn background(&self, direction: hall::Vec3) -> hall::Rgb {
            self.$f.background(direction)
        }
    };
}
pub(crate) use scene_data_of;

/// A sphere of material `m` (an index into its scene's table).
pub fn glass_sphere(center: Vec3, radius: f32, m: u32) -> Shape {
    Shape::Sphere(Sphere {
        center,
        radius,
        surface: Surface::Uniform(m),
    })
}

/// An infinite floor of material `m` at y = 0 under `lights` (valid), with no ambient light
/// and a black sky: a ray from [`super::host::ABOVE`] along −y hits it at the origin, and its
/// color is the lights' alone. Its node has no children when `m` neither reflects nor
/// transmits.
pub fn lit_floor(m: Material, lights: Vec<Light>) -> ListScene {
    ListScene {
        solids: Vec::new(),
        shapes: vec![Shape::Plane(Plane::infinite(
            Vec3::ZERO,
            Vec3::Y,
            Surface::Uniform(0),
        ))],
        materials: Materials::new(vec![m]).unwrap(),
        lights: self::lights(lights),
        ambient: Rgb::BLACK,
        sky: Sky::uniform(Rgb::BLACK),
    }
}

/// The light table of `list` (valid lights).
pub fn lights(list: Vec<Light>) -> Lights {
    Lights::new(list).unwrap()
}

/// A color's bits, channel by channel (for bit-for-bit comparisons).
pub fn bits(c: Rgb) -> [u32; 3] {
    [c.r.to_bits(), c.g.to_bits(), c.b.to_bits()]
}

/// A scene's geometry with the default occlusion (the walk over `intersect`).
pub struct DefaultWalk<'a>(pub &'a ListScene);

impl Scene for DefaultWalk<'_> {
    fn intersect(&self, ray: &hall::Ray) -> Option<hall::Hit> {
        self.0.intersect(ray)
    }
    scene_data_of!(0);
}

/// The distance along `o + t·d` to triangle `v` by the textbook Möller–Trumbore test in f32,
/// with no error bound (what a host writes by hand): `None` for a miss or a ray in the
/// triangle's plane. A negative `t` is returned as it is.
pub fn naive_triangle_t(v: [Vec3; 3], o: Vec3, d: Vec3) -> Option<f32> {
    let e1 = v[1] - v[0];
    let e2 = v[2] - v[0];
    let pv = d.cross(e2);
    let det = e1.dot(pv);
    if det == 0.0 {
        return None;
    }
    let inv = 1.0 / det;
    let tv = o - v[0];
    let u = tv.dot(pv) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let qv = tv.cross(e1);
    let w = d.dot(qv) * inv;
    if w < 0.0 || u + w > 1.0 {
        return None;
    }
    Some(e2.dot(qv) * inv)
}
