//! The ray tree, in one place for hosts that want it whole: the boundary ([`crate::scene`]), the
//! shading step ([`crate::shader`]), the settings and results ([`crate::settings`]) and the
//! evaluator ([`crate::tracer`]). Each item lives in its own module; this one re-exports them.

pub use crate::error::{PrepareError, Problem, RayKind, TraceError};
pub use crate::scene::{
    CheckedHit, Hit, Lights, MAX_OCCLUDERS, Materials, Ray, Scene, check_hit, check_transmittance,
    occlusion_by_closest_hit, shadow_filter, unit_normal,
};
pub use crate::settings::{
    Bottom, ColorTrace, Counters, FirstHit, MAX_DEPTH_CAP, Medium, Settings, Trace,
};
pub use crate::shader::{HallShader, PhongShader, Shader};
pub use crate::tracer::{SHADING_NORMAL_MIN_COS, SHADOW_EPSILON, Tracer, keep_on_viewer_side};
