//! The map of the collapse's outcome against cohesion: where heaps end,
//! where blocks stand, and whether a band of reproducible slopes exists
//! between them, by every angle definition.
//!
//! Cohesion is set by the granular Bond number Bo, the JKR pull-off force
//! `3πγR*` over the grain weight ([`SoilModel::bond_number`]): the surface
//! energy of a point is the one that gives its Bo. At each Bo, shear
//! modulus and rolling friction the collapse runs `seeds` times (seeds
//! `seed`, `seed + 1`, …), every run through the [`Runner`] and its cache,
//! and the map keeps each run's verdict and its angle by every
//! [`AngleDefinition`]. A point's summary is the fraction that stands and
//! the distribution of each definition's angle over the heaps (not only
//! the mean). A **band** is a run of consecutive Bo (at one modulus and
//! rolling friction) where at least `reproducible_fraction` of the seeds
//! give a heap whose angle lies in `band_deg`: what a calibration needs to
//! hit a measured angle reliably.

mod plot;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use scenarios::{AngleDefinition, CollapseConfig, Observables, SoilModel};
use serde::{Deserialize, Serialize};

use crate::collapse_plots::collapse_profile;
use crate::error::CalibError;
use crate::record::run_spec;
use crate::report_md::write_atomic;
use crate::run_spec::Scenario;
use crate::runner::Runner;
use plot::repose_map_plot;

/// What to map. The default is the 50 mm walled slice's soil of
/// `data/collapse/slice_50mm.json` (G 7.07 MPa, μs 0.36, μr 0.30,
/// e 0.225, ν 0.2) through the heap-to-block transition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ReposeMapConfig {
    /// The model every point starts from. Default: the paper's Table 1
    /// soil with G 7.07 MPa, μs 0.36, μr 0.30, e 0.225.
    pub base_model: SoilModel,
    /// Granular Bond numbers (pull-off over grain weight), increasing.
    /// Default: 2, 4, … 14, then 15, 16, … 20, 22, 25 (γ 0.18-2.3 J/m² for
    /// the paper's 2.5 mm grains of 1661 kg/m³; the transition from heaps to
    /// standing blocks lies near Bo 16-22, γ 1.5-2.0 J/m²).
    pub bond_numbers: Vec<f64>,
    /// Shear moduli (Pa). Default: 7.07 MPa.
    pub shear_moduli: Vec<f64>,
    /// Soil-soil rolling friction coefficients. Default: 0.30.
    pub rolling_frictions: Vec<f64>,
    /// Seeds a point (at least 1). Default: 5.
    pub seeds: usize,
    /// The first seed. Default: 1.
    pub seed: u64,
    /// The slope band a calibration aims into (°). Default: 40-60°.
    pub band_deg: (f64, f64),
    /// The fraction of a point's seeds that must give a heap in the band
    /// for the point to count as reproducible. Default: 0.8 (4 of 5).
    pub reproducible_fraction: f64,
}

impl Default for ReposeMapConfig {
    fn default() -> Self {
        let mut m = SoilModel::default();
        m.soil.shear_modulus = 7.07e6;
        m.soil_soil.static_friction = 0.36;
        m.soil_soil.rolling_friction = 0.30;
        m.soil_soil.restitution = 0.225;
        Self {
            base_model: m,
            bond_numbers: vec![
                2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 15.0, 16.0, 17.0, 18.0, 19.0, 20.0, 22.0, 25.0,
            ],
            shear_moduli: vec![7.07e6],
            rolling_frictions: vec![0.30],
            seeds: 5,
            seed: 1,
            band_deg: (40.0, 60.0),
            reproducible_fraction: 0.8,
        }
    }
}

impl ReposeMapConfig {
    /// Checks every field; `file` names the source in the error.
    pub fn validate(&self, file: &str) -> Result<(), CalibError> {
        let bad = |field: &str, reason: String| {
            Err(CalibError::Config { file: file.to_string(), field: field.to_string(), reason })
        };
        if let Err(e) = self.base_model.table() {
            return bad("base_model", e.to_string());
        }
        if self.bond_numbers.is_empty() || self.bond_numbers.iter().any(|b| !(b.is_finite() && *b >= 0.0)) {
            return bad("bond_numbers", "needs at least one Bond number, each finite and >= 0".into());
        }
        if self.bond_numbers.windows(2).any(|w| w[1] <= w[0]) {
            return bad("bond_numbers", "must increase".into());
        }
        if self.shear_moduli.is_empty() || self.shear_moduli.iter().any(|g| !(g.is_finite() && *g > 0.0)) {
            return bad("shear_moduli", "needs at least one modulus, each > 0 Pa".into());
        }
        if self.rolling_frictions.is_empty()
            || self.rolling_frictions.iter().any(|m| !(m.is_finite() && *m >= 0.0))
        {
            return bad("rolling_frictions", "needs at least one coefficient, each >= 0".into());
        }
        if self.seeds == 0 {
            return bad("seeds", "at least one seed a point".into());
        }
        let (lo, hi) = self.band_deg;
        if !(lo.is_finite() && hi.is_finite() && 0.0 < lo && lo < hi && hi < 90.0) {
            return bad("band_deg", format!("[{lo}, {hi}] must satisfy 0 < low < high < 90"));
        }
        if !(self.reproducible_fraction > 0.0 && self.reproducible_fraction <= 1.0) {
            return bad(
                "reproducible_fraction",
                format!("{} must lie in (0, 1]", self.reproducible_fraction),
            );
        }
        Ok(())
    }

    /// The model of a point: the base with the modulus, the rolling
    /// friction and the surface energy that gives Bond number `bond` for
    /// grains of `radius`.
    pub fn model_at(&self, shear_modulus: f64, rolling_friction: f64, bond: f64, radius: f64) -> SoilModel {
        let mut m = self.base_model.clone();
        m.soil.shear_modulus = shear_modulus;
        m.soil_soil.rolling_friction = rolling_friction;
        m.soil_soil.surface_energy = 1.0;
        let per_unit = m.bond_number(radius);
        m.soil_soil.surface_energy = bond / per_unit;
        m
    }
}

/// One run of the map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct MapRun {
    /// Its seed.
    pub seed: u64,
    /// Whether the block stood.
    pub stands: bool,
    /// The angle by each definition (°; 90 when it stands, NaN where the
    /// definition reads nothing), by definition name.
    pub angles: BTreeMap<String, f64>,
    /// Its cache key.
    pub key: String,
}

/// The distribution of one definition's angle over a point's heaps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct AngleSpread {
    /// Heaps read by the definition.
    pub heaps: usize,
    /// Mean (°; NaN with no heap).
    pub mean: f64,
    /// Sample standard deviation (°; NaN with fewer than two heaps).
    pub sd: f64,
    /// Smallest, median and largest (°; NaN with no heap).
    pub min: f64,
    /// See `min`.
    pub median: f64,
    /// See `min`.
    pub max: f64,
    /// The fraction of all the point's runs that are heaps in the band.
    pub in_band: f64,
}

impl AngleSpread {
    fn of(angles: &[f64], runs: usize, band: (f64, f64)) -> Self {
        let mut a: Vec<f64> = angles.iter().copied().filter(|v| v.is_finite()).collect();
        a.sort_by(f64::total_cmp);
        let n = a.len();
        let mean = if n > 0 { a.iter().sum::<f64>() / n as f64 } else { f64::NAN };
        let sd = if n > 1 {
            (a.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            f64::NAN
        };
        let median = match n {
            0 => f64::NAN,
            _ if n % 2 == 1 => a[n / 2],
            _ => 0.5 * (a[n / 2 - 1] + a[n / 2]),
        };
        let in_band = a.iter().filter(|v| (band.0..=band.1).contains(*v)).count() as f64 / runs.max(1) as f64;
        Self {
            heaps: n,
            mean,
            sd,
            min: a.first().copied().unwrap_or(f64::NAN),
            median,
            max: a.last().copied().unwrap_or(f64::NAN),
            in_band,
        }
    }
}

/// One point of the map: its settings, its runs, their summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct MapPoint {
    /// Shear modulus (Pa).
    pub shear_modulus: f64,
    /// Rolling friction.
    pub rolling_friction: f64,
    /// Granular Bond number.
    pub bond: f64,
    /// The surface energy that gives it (J/m²).
    pub surface_energy: f64,
    /// The width of the collapse that ran (m; a preset may switch slices
    /// with the cohesion).
    pub box_width: f64,
    /// The runs, by seed.
    pub runs: Vec<MapRun>,
    /// The fraction that stood.
    pub stand_fraction: f64,
    /// Each definition's angle over the heaps, by definition name.
    pub spread: BTreeMap<String, AngleSpread>,
}

/// A run of consecutive Bond numbers (at one modulus and rolling friction)
/// whose points are reproducible in the band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Band {
    /// The definition.
    pub definition: AngleDefinition,
    /// Shear modulus (Pa).
    pub shear_modulus: f64,
    /// Rolling friction.
    pub rolling_friction: f64,
    /// The first and last Bond number of the run.
    pub bond: (f64, f64),
    /// The heaps' angles over the run's points, smallest and largest (°).
    pub angle_range: (f64, f64),
}

/// The map and what it shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ReposeMap {
    /// The config it ran.
    pub config: ReposeMapConfig,
    /// The fidelity preset's name.
    pub fidelity: String,
    /// The points, by modulus, rolling friction, then Bond number.
    pub points: Vec<MapPoint>,
    /// Every band found, by definition.
    pub bands: Vec<Band>,
    /// The answer in sentences, one a definition.
    pub findings: Vec<String>,
}

/// Runs the map on `collapse` (a preset or a custom set-up); returns it
/// with every run's observables, in the order of the points' runs.
pub fn repose_map(
    cfg: &ReposeMapConfig,
    collapse: &CollapseConfig,
    fidelity: &str,
    runner: &Runner,
) -> Result<(ReposeMap, Vec<Observables>), CalibError> {
    cfg.validate("repose map config")?;
    collapse.validate().map_err(|e| CalibError::Config {
        file: "collapse config".into(),
        field: "collapse".into(),
        reason: e.to_string(),
    })?;
    let scenario = Scenario::Collapse(collapse.clone());
    let r = collapse.particle_radius;
    let mut specs = Vec::new();
    let mut meta = Vec::new();
    for &g in &cfg.shear_moduli {
        for &mu_r in &cfg.rolling_frictions {
            for &bond in &cfg.bond_numbers {
                let model = cfg.model_at(g, mu_r, bond, r);
                for s in 0..cfg.seeds {
                    let seed = cfg.seed + s as u64;
                    let label = format!("map G {:.3} MPa, mu_r {mu_r}, Bo {bond}, seed {seed}", g * 1e-6);
                    specs.push(run_spec(label, &scenario, fidelity, model.clone(), seed));
                }
                meta.push((g, mu_r, bond, model));
            }
        }
    }
    let obs = runner.run("repose map", &specs)?;
    let mut points = Vec::with_capacity(meta.len());
    for (k, (g, mu_r, bond, model)) in meta.into_iter().enumerate() {
        let block = k * cfg.seeds..(k + 1) * cfg.seeds;
        let runs: Vec<MapRun> = specs[block.clone()]
            .iter()
            .zip(&obs[block])
            .map(|(sp, o)| map_run(sp.seed, sp.key(), o))
            .collect();
        points.push(summarise(cfg, g, mu_r, bond, &model, collapse.box_width, runs));
    }
    let bands = find_bands(cfg, &points);
    let findings = findings(cfg, &points, &bands);
    Ok((ReposeMap { config: cfg.clone(), fidelity: fidelity.into(), points, bands, findings }, obs))
}

/// Writes `map.json`, `map.md`, `map.svg` and the side view of every run
/// (`profiles/G…MPa_mur…_Bo…_seed….svg`, the face drawn thick) into `dir`;
/// returns the files.
pub fn write_repose_map(
    map: &ReposeMap,
    runs: &[Observables],
    dir: &Path,
) -> Result<Vec<PathBuf>, CalibError> {
    let io = |p: &Path| {
        let p = p.display().to_string();
        move |e: std::io::Error| CalibError::Io { path: p.clone(), reason: e.to_string() }
    };
    let profiles = dir.join("profiles");
    std::fs::create_dir_all(&profiles).map_err(io(&profiles))?;
    let json = dir.join("map.json");
    write_atomic(&json, &serde_json::to_string_pretty(map).expect("the map serializes"))?;
    let md = dir.join("map.md");
    write_atomic(&md, &markdown(map))?;
    let svg = dir.join("map.svg");
    repose_map_plot(map, &svg)?;
    let mut files = vec![json, md, svg];
    let mut k = 0;
    for p in &map.points {
        for r in &p.runs {
            let title = format!(
                "G {:.3} MPa, μr {}, Bo {}, seed {}",
                p.shear_modulus * 1e-6,
                p.rolling_friction,
                p.bond,
                r.seed
            );
            // The file name is the title without spaces and commas.
            let name: String = title.replace(", ", "_").replace(' ', "").replace('μ', "mu");
            let path = profiles.join(format!("{name}.svg"));
            collapse_profile(&runs[k], &title, AngleDefinition::Face, &path)?;
            files.push(path);
            k += 1;
        }
    }
    Ok(files)
}

/// The map as a report: the findings, then a table a point.
pub fn markdown(map: &ReposeMap) -> String {
    let mut s = String::new();
    let c = &map.config;
    let _ = writeln!(
        s,
        "# Repose map\n\nThe collapse at `{}` fidelity, {} seeds a point, against the granular Bond number \
         (JKR pull-off over grain weight). A point is reproducible when at least {:.0} % of its seeds give a \
         heap in {}-{}°. Angle definitions: `docs/reference/scenarios/collapse.md`.\n",
        map.fidelity,
        c.seeds,
        100.0 * c.reproducible_fraction,
        c.band_deg.0,
        c.band_deg.1
    );
    let grain = &c.base_model.grain;
    if !grain.is_sphere() {
        let _ = writeln!(
            s,
            "Grains: {} (a clump of the sphere's volume; the Bond number is the sphere's at the same surface \
             energy).\n",
            grain.label()
        );
    }
    for f in &map.findings {
        let _ = writeln!(s, "- {f}");
    }
    let _ = writeln!(
        s,
        "\n| G (MPa) | μr | Bo | γ (J/m²) | width (mm) | stands | line fit median [min, max] | face median [min, max] | top to toe median [min, max] |\n|---|---|---|---|---|---|---|---|---|"
    );
    for p in &map.points {
        let cell = |d: AngleDefinition| {
            let a = &p.spread[d.name()];
            if a.heaps == 0 {
                "—".to_string()
            } else {
                format!("{:.1} [{:.1}, {:.1}] ({} heaps)", a.median, a.min, a.max, a.heaps)
            }
        };
        let _ = writeln!(
            s,
            "| {:.3} | {} | {} | {:.3} | {:.0} | {}/{} | {} | {} | {} |",
            p.shear_modulus * 1e-6,
            p.rolling_friction,
            p.bond,
            p.surface_energy,
            p.box_width * 1e3,
            p.runs.iter().filter(|r| r.stands).count(),
            p.runs.len(),
            cell(AngleDefinition::LineFit),
            cell(AngleDefinition::Face),
            cell(AngleDefinition::TopToToe)
        );
    }
    s
}

fn map_run(seed: u64, key: String, o: &Observables) -> MapRun {
    let stands = o.get("stands").unwrap_or(0.0) > 0.5;
    let angles = AngleDefinition::ALL
        .iter()
        .map(|d| (d.name().to_string(), o.get(d.observable()).unwrap_or(f64::NAN)))
        .collect();
    MapRun { seed, stands, angles, key }
}

fn summarise(
    cfg: &ReposeMapConfig,
    shear_modulus: f64,
    rolling_friction: f64,
    bond: f64,
    model: &SoilModel,
    box_width: f64,
    runs: Vec<MapRun>,
) -> MapPoint {
    let n = runs.len();
    let stand_fraction = runs.iter().filter(|r| r.stands).count() as f64 / n.max(1) as f64;
    let spread = AngleDefinition::ALL
        .iter()
        .map(|d| {
            let heaps: Vec<f64> = runs.iter().filter(|r| !r.stands).map(|r| r.angles[d.name()]).collect();
            (d.name().to_string(), AngleSpread::of(&heaps, n, cfg.band_deg))
        })
        .collect();
    MapPoint {
        shear_modulus,
        rolling_friction,
        bond,
        surface_energy: model.soil_soil.surface_energy,
        box_width,
        runs,
        stand_fraction,
        spread,
    }
}

/// The bands: for each definition and each (modulus, rolling friction),
/// the maximal runs of consecutive points whose in-band fraction reaches
/// the reproducible fraction.
fn find_bands(cfg: &ReposeMapConfig, points: &[MapPoint]) -> Vec<Band> {
    let mut bands = Vec::new();
    for d in AngleDefinition::ALL {
        for &g in &cfg.shear_moduli {
            for &mu_r in &cfg.rolling_frictions {
                let line: Vec<&MapPoint> =
                    points.iter().filter(|p| p.shear_modulus == g && p.rolling_friction == mu_r).collect();
                let ok = |p: &MapPoint| p.spread[d.name()].in_band >= cfg.reproducible_fraction - 1e-12;
                let mut i = 0;
                while i < line.len() {
                    if !ok(line[i]) {
                        i += 1;
                        continue;
                    }
                    let j = (i..line.len()).take_while(|&j| ok(line[j])).last().unwrap_or(i);
                    let (lo, hi) =
                        line[i..=j].iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                            let s = &p.spread[d.name()];
                            (a.min(s.min), b.max(s.max))
                        });
                    bands.push(Band {
                        definition: d,
                        shear_modulus: g,
                        rolling_friction: mu_r,
                        bond: (line[i].bond, line[j].bond),
                        angle_range: (lo, hi),
                    });
                    i = j + 1;
                }
            }
        }
    }
    bands
}

fn findings(cfg: &ReposeMapConfig, points: &[MapPoint], bands: &[Band]) -> Vec<String> {
    let (lo, hi) = cfg.band_deg;
    let mut out = Vec::new();
    // Where heaps end and blocks stand, per modulus and rolling friction.
    for &g in &cfg.shear_moduli {
        for &mu_r in &cfg.rolling_frictions {
            let line: Vec<&MapPoint> =
                points.iter().filter(|p| p.shear_modulus == g && p.rolling_friction == mu_r).collect();
            let last_heaps =
                line.iter().filter(|p| p.stand_fraction == 0.0).map(|p| p.bond).fold(f64::NAN, f64::max);
            let first_stands =
                line.iter().find(|p| p.stand_fraction == 1.0).map(|p| p.bond).unwrap_or(f64::NAN);
            let heaps = if last_heaps.is_nan() {
                "no Bo where every seed heaps".to_string()
            } else {
                format!("every seed a heap up to Bo {last_heaps}")
            };
            let stands = if first_stands.is_nan() {
                "no Bo mapped where every seed stands".to_string()
            } else {
                format!("every seed a standing block from Bo {first_stands}")
            };
            out.push(format!("G {:.3} MPa, μr {mu_r}: {heaps}, {stands}", g * 1e-6));
        }
    }
    for d in AngleDefinition::ALL {
        let mine: Vec<&Band> = bands.iter().filter(|b| b.definition == d).collect();
        if mine.is_empty() {
            let steepest = points
                .iter()
                .filter(|p| p.spread[d.name()].heaps > 0)
                .max_by(|a, b| a.spread[d.name()].median.total_cmp(&b.spread[d.name()].median));
            let s = match steepest {
                Some(p) => format!(
                    "; the steepest median heap is {:.1}° (G {:.3} MPa, μr {}, Bo {}, {} of {} seeds heaps)",
                    p.spread[d.name()].median,
                    p.shear_modulus * 1e-6,
                    p.rolling_friction,
                    p.bond,
                    p.spread[d.name()].heaps,
                    p.runs.len()
                ),
                None => String::new(),
            };
            out.push(format!("{}: no reproducible band of {lo}-{hi}° slopes{s}", d.name()));
        } else {
            let list: Vec<String> = mine
                .iter()
                .map(|b| {
                    format!(
                        "Bo {}-{} at G {:.3} MPa, μr {} ({:.1}-{:.1}°)",
                        b.bond.0,
                        b.bond.1,
                        b.shear_modulus * 1e-6,
                        b.rolling_friction,
                        b.angle_range.0,
                        b.angle_range.1
                    )
                })
                .collect();
            out.push(format!("{}: reproducible {lo}-{hi}° slopes at {}", d.name(), list.join("; ")));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(seed: u64, stands: bool, face: f64) -> MapRun {
        let a = if stands { 90.0 } else { face };
        let angles = AngleDefinition::ALL
            .iter()
            .map(|d| {
                (
                    d.name().to_string(),
                    if *d == AngleDefinition::Face {
                        a
                    } else if stands {
                        90.0
                    } else {
                        25.0
                    },
                )
            })
            .collect();
        MapRun { seed, stands, angles, key: String::new() }
    }

    #[test]
    fn a_band_is_the_run_of_points_reproducible_in_the_slope_band() {
        let cfg = ReposeMapConfig { bond_numbers: vec![1.0, 2.0, 3.0, 4.0], seeds: 5, ..Default::default() };
        let m = SoilModel::default();
        let pts = vec![
            summarise(&cfg, 7.07e6, 0.3, 1.0, &m, 0.05, (1..=5).map(|s| run(s, false, 30.0)).collect()),
            summarise(
                &cfg,
                7.07e6,
                0.3,
                2.0,
                &m,
                0.05,
                (1..=5).map(|s| run(s, false, 45.0 + s as f64)).collect(),
            ),
            // Four heaps in the band and one standing block: 0.8, still reproducible.
            summarise(&cfg, 7.07e6, 0.3, 3.0, &m, 0.05, (1..=5).map(|s| run(s, s == 5, 55.0)).collect()),
            summarise(&cfg, 7.07e6, 0.3, 4.0, &m, 0.05, (1..=5).map(|s| run(s, s > 2, 50.0)).collect()),
        ];
        assert_eq!(pts[2].stand_fraction, 0.2);
        assert_eq!(pts[2].spread["face"].heaps, 4);
        assert!((pts[1].spread["face"].median - 48.0).abs() < 1e-12);
        let bands = find_bands(&cfg, &pts);
        assert_eq!(bands.len(), 1, "{bands:?}");
        assert_eq!(bands[0].definition, AngleDefinition::Face);
        assert_eq!(bands[0].bond, (2.0, 3.0));
        assert_eq!(bands[0].angle_range, (46.0, 55.0));
        let f = findings(&cfg, &pts, &bands);
        assert!(
            f.iter().any(|s| s.starts_with("line_fit: no reproducible band") && s.contains("25.0°")),
            "{f:?}"
        );
        assert!(f.iter().any(|s| s.starts_with("face: reproducible 40-60° slopes at Bo 2-3")), "{f:?}");
        assert!(
            f[0].contains("heap up to Bo 2") && f[0].contains("no Bo mapped where every seed stands"),
            "{f:?}"
        );
    }

    #[test]
    fn a_point_gets_the_surface_energy_of_its_bond_number() {
        let cfg = ReposeMapConfig::default();
        let m = cfg.model_at(2e6, 0.1, 4.5, 2.5e-3);
        assert!((m.bond_number(2.5e-3) - 4.5).abs() < 1e-12);
        assert_eq!((m.soil.shear_modulus, m.soil_soil.rolling_friction), (2e6, 0.1));
    }

    #[test]
    fn bad_map_configs_name_the_field() {
        let field = |c: ReposeMapConfig| match c.validate("map.json") {
            Err(CalibError::Config { file, field, .. }) => {
                assert_eq!(file, "map.json");
                field
            }
            other => panic!("{other:?}"),
        };
        assert_eq!(
            field(ReposeMapConfig { bond_numbers: vec![2.0, 1.0], ..Default::default() }),
            "bond_numbers"
        );
        assert_eq!(field(ReposeMapConfig { seeds: 0, ..Default::default() }), "seeds");
        assert_eq!(field(ReposeMapConfig { band_deg: (60.0, 40.0), ..Default::default() }), "band_deg");
        assert_eq!(field(ReposeMapConfig { shear_moduli: vec![], ..Default::default() }), "shear_moduli");
    }
}
