//! Renders the default scene to `hall.png` (placeholder until the ray tree lands: local Hall
//! shading of two spheres over a plane, no secondary rays).

use hall::{Light, Material, Rgb, ShadingGeometry, Vec3, shading};

fn main() {
    let (w, h) = (512u32, 384u32);
    let eye = Vec3::new(0.0, 1.0, 5.0);
    let spheres = [
        (Vec3::new(-0.9, 1.0, 0.0), 1.0, Material::plastic(Rgb::new(0.8, 0.2, 0.1))),
        (Vec3::new(1.2, 0.8, -0.5), 0.8, Material::plastic(Rgb::new(0.1, 0.3, 0.8))),
    ];
    let lights = [
        Light::point(Vec3::new(-4.0, 6.0, 4.0), Rgb::new(1.0, 0.95, 0.85)),
        Light::point(Vec3::new(5.0, 4.0, 2.0), Rgb::new(0.3, 0.35, 0.5)),
    ];
    let mut img = image::RgbImage::new(w, h);
    for (x, y, px) in img.enumerate_pixels_mut() {
        let u = (x as f32 + 0.5) / w as f32 * 2.0 - 1.0;
        let v = 1.0 - (y as f32 + 0.5) / h as f32 * 2.0;
        let d = Vec3::new(u * 0.75, v * 0.75 * h as f32 / w as f32, -1.0).normalize();
        let mut best = (f32::INFINITY, None);
        for (c, r, m) in &spheres {
            let oc = eye - *c;
            let b = oc.dot(d);
            let disc = b * b - (oc.length_squared() - r * r);
            if disc > 0.0 {
                let t = -b - disc.sqrt();
                if t > 0.0 && t < best.0 {
                    best = (t, Some((*c, *m)));
                }
            }
        }
        let color = match best {
            (t, Some((c, m))) => {
                let p = eye + t * d;
                let g = ShadingGeometry::facing(-d, (p - c).normalize(), 1.0, m.ior);
                let samples: Vec<_> = lights.iter().filter_map(|l| l.sample(p)).collect();
                shading::shade_local(&m, &g, &samples, &[], Rgb::splat(0.08)).total()
            }
            _ => Rgb::new(0.05, 0.05, 0.08),
        };
        let enc = |c: f32| (c.clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0 + 0.5) as u8;
        *px = image::Rgb([enc(color.r), enc(color.g), enc(color.b)]);
    }
    img.save("hall.png").expect("write hall.png");
    println!("wrote hall.png ({w}x{h})");
}
