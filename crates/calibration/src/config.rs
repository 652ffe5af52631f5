//! The calibration config: target, factors, stage settings. Defaults are
//! the paper's (Tables 1-2, 53°); `data/calibration/paper.json` is the same
//! config written out.

use std::path::Path;

use scenarios::{AngleDefinition, SoilModel};
use serde::{Deserialize, Serialize};

use crate::error::CalibError;
use crate::json_file::read_json;
use crate::parameter::Parameter;

/// One factor of the screening design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FactorSpec {
    /// Name in reports (the paper's letter and a word).
    pub name: String,
    /// What it sets.
    pub parameter: Parameter,
    /// Value at the low level (SI units).
    pub low: f64,
    /// Value at the high level (SI units).
    pub high: f64,
    /// Code the factor on a logarithmic scale: coded 0 is the geometric
    /// mean of low and high, and moves (the steepest-ascent path, a moved
    /// region) are multiplicative. Default: false; true for the shear
    /// modulus in the default config, whose levels span a factor of 50.
    #[serde(default)]
    pub log_scale: bool,
}

impl FactorSpec {
    /// Whether this is a dummy factor.
    pub fn is_dummy(&self) -> bool {
        self.parameter == Parameter::Dummy
    }

    /// The value an unselected factor is held at after screening: its
    /// centre, except the shear modulus, held at its low level (the time
    /// step scales as 1/√G, so the low level is the cheapest to simulate,
    /// and the screening found the modulus insignificant).
    pub fn held_value(&self) -> f64 {
        if self.parameter == Parameter::ShearModulus {
            self.low
        } else {
            self.actual(0.0)
        }
    }

    /// The value on the coding scale (ln v for a log-scale factor).
    pub fn to_scale(&self, v: f64) -> f64 {
        if self.log_scale {
            v.ln()
        } else {
            v
        }
    }

    /// The inverse of [`FactorSpec::to_scale`].
    pub fn from_scale(&self, u: f64) -> f64 {
        if self.log_scale {
            u.exp()
        } else {
            u
        }
    }

    /// Low and high on the coding scale.
    pub fn scale_range(&self) -> (f64, f64) {
        (self.to_scale(self.low), self.to_scale(self.high))
    }

    /// A copy with the range `[lo, hi]` given on the coding scale, kept
    /// inside the parameter's domain (shifted, then cut, at its bounds).
    pub fn with_scale_range(&self, mut lo: f64, mut hi: f64) -> Self {
        let (dlo, dhi) = self.parameter.domain();
        let (slo, shi) = (self.to_scale(dlo.max(f64::MIN_POSITIVE)), self.to_scale(dhi));
        if lo < slo {
            hi += slo - lo;
            lo = slo;
        }
        if hi > shi {
            lo = (lo - (hi - shi)).max(slo);
            hi = shi;
        }
        Self { low: self.from_scale(lo), high: self.from_scale(hi), ..self.clone() }
    }

    /// Actual value at a coded level.
    pub fn actual(&self, coded: f64) -> f64 {
        let (lo, hi) = self.scale_range();
        self.from_scale(0.5 * (lo + hi) + 0.5 * (hi - lo) * coded)
    }
}

/// Screening stage settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ScreeningConfig {
    /// Plackett-Burman runs. Default: 12 (the paper's).
    pub runs: usize,
    /// Centre points. Default: 1 (Table 3's run 13).
    pub center_points: usize,
    /// Significance level for picking factors. Default: 0.05.
    pub alpha: f64,
    /// At most this many factors go on. Default: 4 (the paper's A-D).
    pub max_factors: usize,
    /// At least this many go on, the largest effects filling up. Default: 2.
    pub min_factors: usize,
    /// Above this fraction of standing (90°) runs the region is saturated
    /// and is moved (see the crate docs). Default: 0.34 (4 of 13 may
    /// stand: the censored fit of 7 terms still has 9 open runs).
    pub max_censored_fraction: f64,
    /// How many times the region may be moved. Default: 3.
    pub max_contractions: usize,
}

impl Default for ScreeningConfig {
    fn default() -> Self {
        Self {
            runs: 12,
            center_points: 1,
            alpha: 0.05,
            max_factors: 4,
            min_factors: 2,
            max_censored_fraction: 0.34,
            max_contractions: 3,
        }
    }
}

/// Steepest-ascent stage settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct AscentConfig {
    /// Points on the path across the screening region. Default: 5 (Table 5).
    pub steps: usize,
    /// Extra steps beyond the region when the target is not bracketed.
    /// Default: 4.
    pub max_extensions: usize,
    /// Bisections of the bracketing step when its upper end stands or
    /// misses by more than `refine_above_percent`. Default: 2.
    pub refinements: usize,
    /// See `refinements`. Default: 10 %.
    pub refine_above_percent: f64,
}

impl Default for AscentConfig {
    fn default() -> Self {
        Self { steps: 5, max_extensions: 4, refinements: 2, refine_above_percent: 10.0 }
    }
}

/// Response-surface stage settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SurfaceConfig {
    /// Centre points of the Box-Behnken design. Default: 5 (Table 6).
    pub center_points: usize,
    /// p value above which backward elimination drops a term. Default: 0.1.
    pub alpha_out: f64,
    /// Times the region may be halved when too many runs stand. Default: 1.
    pub max_shrinks: usize,
}

impl Default for SurfaceConfig {
    fn default() -> Self {
        Self { center_points: 5, alpha_out: 0.1, max_shrinks: 1 }
    }
}

/// Verification settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct VerifyConfig {
    /// Seeds of the verification runs at the optimum. Default: 3.
    pub seeds: usize,
}

impl Default for VerifyConfig {
    fn default() -> Self {
        Self { seeds: 3 }
    }
}

/// The whole calibration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct CalibrationConfig {
    /// Measured angle of repose (degrees). Default: 53 (the paper's).
    pub target_angle_deg: f64,
    /// How the measured angle was read, and so how every simulated heap is
    /// read (`line_fit`, `face`, `top_to_toe`; `docs/reference/scenarios/collapse.md`). It
    /// replaces the collapse config's own. Default: `face`, the paper's
    /// "new inclined surface" (the argument: `docs/reference/scenarios/collapse.md`).
    pub angle_definition: AngleDefinition,
    /// The model every run starts from; factors override their parameter.
    /// Default: the paper's Table 1 (soil 1661 kg/m³, PMMA walls), soil-wall
    /// e 0.3, μ_s 0.3, μ_r 0.2, no wall cohesion.
    pub base_model: SoilModel,
    /// Screening factors. Default: Table 2 (A-F real, G-K dummies).
    pub factors: Vec<FactorSpec>,
    /// Screening.
    pub screening: ScreeningConfig,
    /// Steepest ascent.
    pub ascent: AscentConfig,
    /// Response surface.
    pub surface: SurfaceConfig,
    /// Verification.
    pub verify: VerifyConfig,
    /// The probe of a jump from heaps to standing blocks on the path
    /// (`crate::jump`).
    pub jump: JumpConfig,
    /// Base seed of the particle factory; run `i` of a stage uses
    /// `seed + i` so that replicated points differ. Default: 1.
    pub seed: u64,
}

impl Default for CalibrationConfig {
    fn default() -> Self {
        let f = |name: &str, parameter, low, high| FactorSpec {
            name: name.into(),
            parameter,
            low,
            high,
            log_scale: parameter == Parameter::ShearModulus,
        };
        let mut factors = vec![
            f("A shear modulus", Parameter::ShearModulus, 1.0e6, 50.0e6),
            f("B restitution", Parameter::Restitution, 0.05, 0.4),
            f("C rolling friction", Parameter::RollingFriction, 0.1, 0.5),
            f("D surface energy", Parameter::SurfaceEnergy, 0.5, 4.0),
            f("E Poisson ratio", Parameter::PoissonRatio, 0.1, 0.3),
            f("F static friction", Parameter::StaticFriction, 0.1, 0.5),
        ];
        for l in ["G", "H", "I", "J", "K"] {
            factors.push(f(&format!("{l} dummy"), Parameter::Dummy, -1.0, 1.0));
        }
        Self {
            target_angle_deg: 53.0,
            angle_definition: AngleDefinition::Face,
            base_model: SoilModel::default(),
            factors,
            screening: ScreeningConfig::default(),
            ascent: AscentConfig::default(),
            surface: SurfaceConfig::default(),
            verify: VerifyConfig::default(),
            jump: JumpConfig::default(),
            seed: 1,
        }
    }
}

impl CalibrationConfig {
    /// Reads and validates a config file; errors name the file and field.
    pub fn load(path: &Path) -> Result<Self, CalibError> {
        let file = path.display().to_string();
        let cfg: Self = read_json(path)?;
        cfg.validate(&file)?;
        Ok(cfg)
    }

    /// Checks every field; `file` names the source in the error.
    pub fn validate(&self, file: &str) -> Result<(), CalibError> {
        let bad =
            |field: String, reason: String| Err(CalibError::Config { file: file.to_string(), field, reason });
        let t = self.target_angle_deg;
        if !(t.is_finite() && t > 0.0 && t < 90.0) {
            return bad("target_angle_deg".into(), format!("{t} must lie in (0, 90) degrees"));
        }
        if let Err(e) = self.base_model.table() {
            return bad("base_model".into(), e.to_string());
        }
        let real = self.factors.iter().filter(|f| !f.is_dummy()).count();
        if real < 2 {
            return bad("factors".into(), format!("{real} real factors: at least 2 are needed"));
        }
        for (i, f) in self.factors.iter().enumerate() {
            let field = format!("factors[{i}] ({})", f.name);
            if !(f.low.is_finite() && f.high.is_finite()) {
                return bad(field, "low and high must be finite".into());
            }
            if f.low >= f.high {
                return bad(
                    field,
                    format!("low = {} must be below high = {} (inverted range)", f.low, f.high),
                );
            }
            let (lo, hi) = f.parameter.domain();
            if f.low < lo || f.high > hi {
                return bad(
                    field,
                    format!("[{}, {}] leaves the physical domain [{lo}, {hi}]", f.low, f.high),
                );
            }
            if !f.is_dummy() && self.factors[..i].iter().any(|o| o.parameter == f.parameter) {
                return bad(field, format!("{:?} is set by two factors", f.parameter));
            }
        }
        if self.factors.len() >= self.screening.runs {
            return bad(
                "screening.runs".into(),
                format!("{} runs cannot screen {} factors", self.screening.runs, self.factors.len()),
            );
        }
        let s = &self.screening;
        if !(s.alpha > 0.0 && s.alpha < 1.0) {
            return bad("screening.alpha".into(), format!("{} must lie in (0, 1)", s.alpha));
        }
        if s.min_factors < 2 || s.min_factors > s.max_factors {
            return bad("screening.min_factors".into(), "need 2 <= min_factors <= max_factors".into());
        }
        if s.max_factors > 7 {
            return bad(
                "screening.max_factors".into(),
                "Box-Behnken designs exist here for 3-7 factors".into(),
            );
        }
        if !(0.0..=1.0).contains(&s.max_censored_fraction) {
            return bad("screening.max_censored_fraction".into(), "must lie in [0, 1]".into());
        }
        if self.ascent.steps < 3 {
            return bad("ascent.steps".into(), "at least 3 points are needed".into());
        }
        if !(self.surface.alpha_out > 0.0 && self.surface.alpha_out < 1.0) {
            return bad("surface.alpha_out".into(), "must lie in (0, 1)".into());
        }
        if self.surface.center_points < 2 {
            return bad("surface.center_points".into(), "at least 2 are needed for pure error".into());
        }
        if !(self.jump.within_deg.is_finite() && self.jump.within_deg > 0.0) {
            return bad("jump.within_deg".into(), format!("{} must be > 0", self.jump.within_deg));
        }
        if self.jump.points > 0 && self.jump.seeds == 0 {
            return bad("jump.seeds".into(), "a probed point needs at least one seed".into());
        }
        if self.verify.seeds == 0 {
            return bad("verify.seeds".into(), "at least one verification run is needed".into());
        }
        Ok(())
    }
}

/// Settings of the jump probe.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct JumpConfig {
    /// Path coordinates probed inside the jump (0 switches the probe off).
    /// Default: 3.
    pub points: usize,
    /// Replicate seeds a point. Default: 3.
    pub seeds: usize,
    /// A run hits the target when its angle is within this many degrees.
    /// Default: 2.
    pub within_deg: f64,
}

impl Default for JumpConfig {
    fn default() -> Self {
        Self { points: 3, seeds: 3, within_deg: 2.0 }
    }
}
