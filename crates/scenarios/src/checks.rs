//! Validation and set-up steps that several scenarios share.

use dem_engine::insertion::{FillTarget, RandomFill, SizeDistribution};
use dem_engine::observe::SettleDetector;
use dem_engine::{ParticleSpec, Region};

use crate::soil::SOIL;
use crate::ScenarioError;

/// A config error naming `field`.
pub(crate) fn bad<T>(field: &str, reason: String) -> Result<T, ScenarioError> {
    Err(ScenarioError::Config { field: field.into(), reason })
}

/// At least two normal stresses (Pa), each finite and positive; `line`
/// names what is fitted through them in the message.
pub(crate) fn normal_stresses(stresses: &[f64], line: &str) -> Result<(), ScenarioError> {
    if stresses.len() < 2 {
        return bad("normal_stresses", format!("at least two are needed for a {line}"));
    }
    if let Some((i, s)) = stresses.iter().enumerate().find(|(_, s)| !(s.is_finite() && **s > 0.0)) {
        return bad(&format!("normal_stresses[{i}]"), format!("{s} Pa must be > 0"));
    }
    Ok(())
}

/// Every named value is finite and positive.
pub(crate) fn positive(fields: &[(&str, f64)]) -> Result<(), ScenarioError> {
    match fields.iter().find(|(_, x)| !(x.is_finite() && *x > 0.0)) {
        Some((name, x)) => bad(name, format!("{x} must be > 0")),
        None => Ok(()),
    }
}

/// A servo's integral time (`servo_integral_time`), where one is given,
/// is finite and positive.
pub(crate) fn integral_time(t: Option<f64>) -> Result<(), ScenarioError> {
    match t {
        Some(x) => positive(&[("servo_integral_time", x)]),
        None => Ok(()),
    }
}

/// A settle detector's threshold (J a particle), under `field`, is
/// finite and positive.
pub(crate) fn settle_detector(field: &str, d: &SettleDetector) -> Result<(), ScenarioError> {
    positive(&[(&format!("{field}.kinetic_energy_per_particle"), d.kinetic_energy_per_particle)])
}

/// The particle radius is positive and every named extent exceeds a
/// particle diameter.
pub(crate) fn radius_and_extents(r: f64, extents: &[(&str, f64)]) -> Result<(), ScenarioError> {
    if !(r.is_finite() && r > 0.0) {
        return bad("particle_radius", format!("{r} must be > 0"));
    }
    for (name, v) in extents {
        if !(v.is_finite() && *v > 2.0 * r) {
            return bad(name, format!("{v} m must exceed a particle diameter {}", 2.0 * r));
        }
    }
    Ok(())
}

/// The size distribution of soil of mean radius `r` with relative
/// half-width `spread` (mono-sized when 0, else uniform in r(1 ± spread)).
pub(crate) fn soil_sizes(r: f64, spread: f64) -> SizeDistribution {
    if spread > 0.0 {
        SizeDistribution::Uniform { min: r * (1.0 - spread), max: r * (1.0 + spread) }
    } else {
        SizeDistribution::Mono { radius: r }
    }
}

/// `count` soil particles drawn from `sizes` by random sequential addition in
/// the box from `min` to (`max_xy`, `height`). Addition near a packing of
/// 0.3 can jam in a thin region for an unlucky seed: the region then grows
/// by a quarter and the factory retries (deterministic, and only for the
/// seeds that need it), up to twice the height.
pub(crate) fn fill_growing(
    min: [f64; 3],
    max_xy: [f64; 2],
    height: f64,
    sizes: SizeDistribution,
    count: usize,
    seed: u64,
    max_attempts: usize,
) -> Result<Vec<ParticleSpec>, ScenarioError> {
    let mut h = height;
    loop {
        let fill = RandomFill {
            region: Region { min, max: [max_xy[0], max_xy[1], h] },
            sizes: sizes.clone(),
            material: SOIL,
            target: FillTarget::Count(count),
            seed,
            max_attempts,
        };
        match fill.generate() {
            Ok(s) => return Ok(s),
            Err(_) if h < 2.0 * height => h *= 1.25,
            Err(e) => return Err(e.into()),
        }
    }
}

/// The sizes a fill draws its sites from, and the radius a site stands
/// for in the fill's volume estimate: the soil's mean radius for spheres,
/// the bounding radius for a clump grain.
pub(crate) fn fill_sizes(
    grain: &crate::grain::GrainShape,
    r: f64,
    radius_spread: f64,
) -> Result<(dem_engine::insertion::SizeDistribution, f64), dem_engine::EngineError> {
    Ok(match grain.clump(r)? {
        None => (soil_sizes(r, radius_spread), r),
        Some((_, bound)) => (dem_engine::insertion::SizeDistribution::Mono { radius: bound }, bound),
    })
}
