use super::*;
use crate::Offset;
use crate::scene::{Ray, Scene};
use crate::shapes::{Solid, diamond_scene, prism_scene};

/// Rays from the camera through a grid over the image, and rays from inside the solids
/// toward the lights: the f32 list scene and its f64 copy see the same surfaces.
fn agree(scene: &ListScene, camera: &Camera) {
    let s64 = Scene64::from_list(scene, false);
    let (w, h) = (64, 48);
    let mut hits = 0;
    for j in 0..h {
        for i in 0..w {
            let (o, d) = camera.ray(i as f32 + 0.5, j as f32 + 0.5, w, h);
            let r32 = Ray::new(o, d);
            let r64 = Ray64 {
                origin: v64(o),
                direction: v64(d),
                t_max: f64::INFINITY,
            };
            let (a, b) = (scene.intersect(&r32), s64.intersect(&r64));
            assert_eq!(a.is_some(), b.is_some(), "pixel ({i}, {j})");
            let (Some(a), Some(b)) = (a, b) else { continue };
            hits += 1;
            let t = f64::from(a.t);
            assert!((t - b.t).abs() <= 1e-4 * t, "({i}, {j}): t {t} vs {}", b.t);
            assert!((v64(a.geometric_normal) - b.normal).length() < 1e-5);
            assert!((v64(a.point) - b.point).length() < 1e-4 * t);
            // From just past the hit, toward each light: the same occlusion.
            let inside = a.point + 1e-3 * d;
            for l in scene.lights.as_slice() {
                let crate::Light::Point { position, .. } = *l else {
                    continue;
                };
                let to = position - inside;
                let (dist, dir) = (to.length(), to.normalize());
                let sh32 = Ray {
                    t_max: 0.999 * dist,
                    ..Ray::new(inside, dir)
                };
                let sh64 = Ray64 {
                    origin: v64(inside),
                    direction: v64(dir),
                    t_max: f64::from(sh32.t_max),
                };
                let o32 = scene.occlusion(&sh32, Offset::Robust).unwrap();
                let o64 = s64.occlusion(&sh64);
                for (x, y) in o32.to_array().into_iter().zip(o64.to_array()) {
                    assert!((f64::from(x) - y).abs() < 1e-4, "{o32:?} vs {o64:?}");
                }
            }
        }
    }
    assert!(hits > w * h / 8, "{hits} hits");
}

#[test]
fn f32_and_f64_solids_agree() {
    let (scene, camera) = prism_scene(1.0);
    agree(&scene, &camera);
    let (scene, camera) = diamond_scene(1.0);
    agree(&scene, &camera);
    // A cube seen from a corner, at a large scale.
    let (mut scene, _) = prism_scene(1.0);
    scene.solids = vec![Solid::cuboid(
        glam::Vec3::splat(1e3),
        glam::Vec3::splat(10.0),
        Surface::Uniform(1),
    )];
    let camera = Camera::look_at(
        glam::Vec3::new(1040.0, 1030.0, 1050.0),
        glam::Vec3::splat(1e3),
        glam::Vec3::Y,
        40.0,
    );
    agree(&scene, &camera);
}
