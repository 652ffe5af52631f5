//! The angle of repose by each definition a laboratory uses, read from one
//! surface profile.
//!
//! A cohesive collapse rarely leaves a clean cone: it leaves a *partial
//! collapse*, full height from the back wall to a crest, then a steep face,
//! a shelf of debris and an apron. Laboratories read such a heap in
//! different ways, and the readings differ by tens of degrees, so every
//! collapse reports all of them and a measurement or a calibration names
//! the one its laboratory used ([`AngleDefinition`]):
//!
//! - **line fit** (`line_fit`): the least-squares line through the stations
//!   after the peak whose heights lie between two fractions of the peak
//!   (20 % and 80 %); the walk from the peak stops where the surface first
//!   drops below the lower fraction or a station is empty. A reading of the
//!   whole slope, as an image-processing script fits it.
//! - **inclined face** (`face`): the steepest coherent segment, what a
//!   person with a protractor reads on "the new inclined surface". Rule:
//!   the profile from the peak to the toe (the last station holding soil
//!   before the first empty one) is split into at most
//!   [`AngleRules::face_max_segments`] runs of consecutive stations, each at
//!   least [`AngleRules::face_min_stations`] long and fitted by its own
//!   least-squares line; the split minimises the total squared residual
//!   (exactly, by dynamic programming), and the number of runs minimises
//!   the Bayesian information criterion `m ln(RSS/m) + (3k − 1) ln m` (m
//!   stations, k runs: two line coefficients a run and k − 1 break points).
//!   The face is the run with the most negative slope. Each slope is a fit
//!   over at least four stations (four grain diameters at the presets), not
//!   a maximum over windows of noise, and a clean heap is one run.
//! - **top edge to toe** (`top_to_toe`): the line from the crest (the last
//!   station, walking out from the peak, still at or above
//!   [`AngleRules::crest_fraction`] of the peak) to the toe (the outer edge
//!   of the last station holding soil, at height zero): the overall run-out
//!   angle `atan(h_crest / (x_toe − x_crest))`.
//!
//! Each reading keeps the end points of its line, so that a plot can show
//! what was measured.

use serde::{Deserialize, Serialize};

use crate::surface::{first_peak, SurfaceProfile};

/// How the angle of repose is read from a collapse's surface profile (see
/// the module docs for each rule).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case", try_from = "String")]
pub enum AngleDefinition {
    /// The least-squares line between fractions of the peak height (the
    /// default: the reading every result before the definitions existed
    /// used).
    #[default]
    LineFit,
    /// The steepest coherent segment of the profile.
    Face,
    /// The line from the crest to the toe.
    TopToToe,
}

impl AngleDefinition {
    /// Every definition, in the order reports list them.
    pub const ALL: [AngleDefinition; 3] =
        [AngleDefinition::LineFit, AngleDefinition::Face, AngleDefinition::TopToToe];

    /// The name in files (`line_fit`, `face`, `top_to_toe`).
    pub fn name(self) -> &'static str {
        match self {
            AngleDefinition::LineFit => "line_fit",
            AngleDefinition::Face => "face",
            AngleDefinition::TopToToe => "top_to_toe",
        }
    }

    /// A definition by its name in files.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|d| d.name() == name)
    }

    /// The names, for error messages (`line_fit, face, top_to_toe`).
    pub fn names() -> String {
        Self::ALL.map(|d| d.name()).join(", ")
    }

    /// The collapse observable that holds the angle by this definition
    /// (`angle_line_fit`, `angle_face`, `angle_top_to_toe`); the collapse's
    /// `angle_of_repose` is the one its config names.
    pub fn observable(self) -> &'static str {
        match self {
            AngleDefinition::LineFit => "angle_line_fit",
            AngleDefinition::Face => "angle_face",
            AngleDefinition::TopToToe => "angle_top_to_toe",
        }
    }

    /// A phrase for reports ("the inclined face: the steepest coherent
    /// segment").
    pub fn describe(self) -> &'static str {
        match self {
            AngleDefinition::LineFit => {
                "line fit: the least-squares line between 20 % and 80 % of the peak height"
            }
            AngleDefinition::Face => "inclined face: the steepest coherent segment of the profile",
            AngleDefinition::TopToToe => "top edge to toe: the line from the crest to the toe",
        }
    }

    /// Whether this is the default ([`AngleDefinition::LineFit`]), for serde's
    /// `skip_serializing_if`.
    pub fn is_default(&self) -> bool {
        *self == AngleDefinition::default()
    }
}

impl TryFrom<String> for AngleDefinition {
    type Error = String;

    /// By name, with an error that lists the names.
    fn try_from(name: String) -> Result<Self, String> {
        Self::from_name(&name)
            .ok_or_else(|| format!("\"{name}\" is not an angle definition (one of {})", Self::names()))
    }
}

/// The rules' parameters (the presets use the defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct AngleRules {
    /// The face: the fewest stations of a run. Default: 4 (20 mm, four
    /// grain diameters, at the presets' 5 mm stations).
    pub face_min_stations: usize,
    /// The face: the most runs the profile is split into. Default: 4
    /// (plateau, face, shelf, apron).
    pub face_max_segments: usize,
    /// Top to toe: the crest is the last station at or above this fraction
    /// of the peak height. Default: 0.9.
    pub crest_fraction: f64,
}

impl Default for AngleRules {
    fn default() -> Self {
        Self { face_min_stations: 4, face_max_segments: 4, crest_fraction: 0.9 }
    }
}

impl AngleRules {
    /// Whether these are the defaults, for serde's `skip_serializing_if`.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// Checks the fields; the error names the field (`face_min_stations`)
    /// and says what is wrong.
    pub fn validate(&self) -> Result<(), (String, String)> {
        if self.face_min_stations < 2 {
            return Err(("face_min_stations".into(), format!("{} must be >= 2", self.face_min_stations)));
        }
        if !(1..=8).contains(&self.face_max_segments) {
            return Err((
                "face_max_segments".into(),
                format!("{} must lie in 1..=8", self.face_max_segments),
            ));
        }
        if !(self.crest_fraction > 0.0 && self.crest_fraction <= 1.0) {
            return Err(("crest_fraction".into(), format!("{} must lie in (0, 1]", self.crest_fraction)));
        }
        Ok(())
    }
}

/// One reading: the angle (°) and the line it was read on, from
/// `(x, h)` to `(x, h)` (m), for plots.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct AngleReading {
    /// The angle (°), `atan(−slope)`.
    pub angle_deg: f64,
    /// Start of the line (x, h), m.
    pub from: (f64, f64),
    /// End of the line (x, h), m.
    pub to: (f64, f64),
}

/// The readings of one profile by every definition (`None` where that
/// definition finds nothing to read).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
pub struct AngleReadings {
    /// [`AngleDefinition::LineFit`].
    pub line_fit: Option<AngleReading>,
    /// [`AngleDefinition::Face`].
    pub face: Option<AngleReading>,
    /// [`AngleDefinition::TopToToe`].
    pub top_to_toe: Option<AngleReading>,
}

impl AngleReadings {
    /// The reading by `d`.
    pub fn get(&self, d: AngleDefinition) -> Option<AngleReading> {
        match d {
            AngleDefinition::LineFit => self.line_fit,
            AngleDefinition::Face => self.face,
            AngleDefinition::TopToToe => self.top_to_toe,
        }
    }
}

/// Reads `p` by every definition; the peak is the highest station at
/// x ≤ `peak_before` (the box's end: a chunk that broke off and toppled
/// further out is not the heap), `slope_band` the line fit's fractions.
pub fn read_angles(
    p: &SurfaceProfile,
    slope_band: (f64, f64),
    rules: &AngleRules,
    peak_before: f64,
) -> AngleReadings {
    AngleReadings {
        line_fit: line_fit(p, slope_band, peak_before),
        face: face(p, rules, peak_before),
        top_to_toe: top_to_toe(p, rules, peak_before),
    }
}

/// The highest station at x ≤ `peak_before` that holds soil: its index and
/// height; `None` when there is none or it is not above the floor.
fn peak(p: &SurfaceProfile, peak_before: f64) -> Option<(usize, f64)> {
    first_peak(p, peak_before).filter(|&(_, h)| h > 0.0)
}

/// The stations from the peak to the toe: the peak's index and one past
/// the last station holding soil before the first empty one.
fn walk_to_toe(p: &SurfaceProfile, peak_before: f64) -> Option<(usize, usize, f64)> {
    let (imax, hmax) = peak(p, peak_before)?;
    let end = (imax..p.x.len()).find(|&i| p.h[i].is_nan()).unwrap_or(p.x.len());
    Some((imax, end, hmax))
}

/// Sums of a run of points, for least-squares lines in O(1) a run.
#[derive(Clone, Copy, Default)]
struct Sums {
    n: f64,
    x: f64,
    h: f64,
    xx: f64,
    xh: f64,
    hh: f64,
}

impl Sums {
    fn add(self, x: f64, h: f64) -> Self {
        Self {
            n: self.n + 1.0,
            x: self.x + x,
            h: self.h + h,
            xx: self.xx + x * x,
            xh: self.xh + x * h,
            hh: self.hh + h * h,
        }
    }

    fn minus(self, o: Self) -> Self {
        Self {
            n: self.n - o.n,
            x: self.x - o.x,
            h: self.h - o.h,
            xx: self.xx - o.xx,
            xh: self.xh - o.xh,
            hh: self.hh - o.hh,
        }
    }

    /// The residual sum of squares of the least-squares line (never below
    /// zero); `None` for fewer than two distinct x.
    fn residual(self) -> Option<f64> {
        let sxx = self.xx - self.x * self.x / self.n;
        if self.n < 2.0 || sxx <= 0.0 {
            return None;
        }
        let sxy = self.xh - self.x * self.h / self.n;
        let syy = self.hh - self.h * self.h / self.n;
        Some((syy - sxy * sxy / sxx).max(0.0))
    }
}

/// A least-squares line through points, as a reading over their x range.
/// Centred sums (the same arithmetic as the line fit always had, so its
/// angles keep their bits).
fn reading_of(pts: &[(f64, f64)]) -> Option<AngleReading> {
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    if sxx == 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let at = |x: f64| my + slope * (x - mx);
    let (x0, x1) = (pts[0].0, pts[pts.len() - 1].0);
    Some(AngleReading { angle_deg: (-slope).atan().to_degrees(), from: (x0, at(x0)), to: (x1, at(x1)) })
}

/// The line fit: see the module docs; `None` when fewer than three
/// stations fall in the band.
pub fn line_fit(p: &SurfaceProfile, (low, high): (f64, f64), peak_before: f64) -> Option<AngleReading> {
    let (imax, hmax) = peak(p, peak_before)?;
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for i in imax..p.x.len() {
        let h = p.h[i];
        if h.is_nan() || h < low * hmax {
            break;
        }
        if h <= high * hmax {
            pts.push((p.x[i], h));
        }
    }
    if pts.len() < 3 {
        return None;
    }
    reading_of(&pts)
}

/// The inclined face: see the module docs; `None` when the walk from the
/// peak to the toe is shorter than one run or no run descends.
pub fn face(p: &SurfaceProfile, rules: &AngleRules, peak_before: f64) -> Option<AngleReading> {
    let (start, end, _) = walk_to_toe(p, peak_before)?;
    let pts: Vec<(f64, f64)> = (start..end).map(|i| (p.x[i], p.h[i])).collect();
    let runs = best_split(&pts, rules.face_min_stations, rules.face_max_segments)?;
    runs.iter()
        .filter_map(|&(a, b)| reading_of(&pts[a..b]))
        .filter(|r| r.angle_deg > 0.0)
        .max_by(|a, b| a.angle_deg.total_cmp(&b.angle_deg))
}

/// The split of `pts` into runs of at least `min_len` consecutive points,
/// at most `max_runs` of them, each fitted by its own line: the least total
/// squared residual for each number of runs (dynamic programming), the
/// number by the Bayesian information criterion (ties to fewer runs).
/// Returns the runs as half-open index ranges, in order.
fn best_split(pts: &[(f64, f64)], min_len: usize, max_runs: usize) -> Option<Vec<(usize, usize)>> {
    let m = pts.len();
    if m < min_len.max(2) {
        return None;
    }
    let mut prefix = vec![Sums::default(); m + 1];
    for (i, &(x, h)) in pts.iter().enumerate() {
        prefix[i + 1] = prefix[i].add(x, h);
    }
    let rss = |a: usize, b: usize| prefix[b].minus(prefix[a]).residual().unwrap_or(f64::INFINITY);
    // cost[k][j]: the least residual splitting pts[..j] into k + 1 runs;
    // from[k][j]: where the last of those runs starts.
    let kmax = max_runs.min(m / min_len).max(1);
    let mut cost = vec![vec![f64::INFINITY; m + 1]; kmax];
    let mut from = vec![vec![0usize; m + 1]; kmax];
    for j in min_len..=m {
        cost[0][j] = rss(0, j);
    }
    for k in 1..kmax {
        for j in (k + 1) * min_len..=m {
            for i in k * min_len..=j - min_len {
                let c = cost[k - 1][i] + rss(i, j);
                if c < cost[k][j] {
                    cost[k][j] = c;
                    from[k][j] = i;
                }
            }
        }
    }
    // A residual of zero (a profile drawn exactly from lines) would make
    // the criterion −∞; below a thousandth of the station spacing squared
    // a station the fit is exact.
    let dx = (pts[m - 1].0 - pts[0].0) / (m - 1).max(1) as f64;
    let floor = m as f64 * (1e-3 * dx).powi(2);
    let mf = m as f64;
    let bic = |k: usize| mf * (cost[k][m].max(floor) / mf).ln() + (3.0 * (k + 1) as f64 - 1.0) * mf.ln();
    let k = (0..kmax)
        .filter(|&k| cost[k][m].is_finite())
        .min_by(|&a, &b| bic(a).total_cmp(&bic(b)).then(a.cmp(&b)))?;
    let mut runs = Vec::with_capacity(k + 1);
    let mut j = m;
    for level in (0..=k).rev() {
        let i = if level == 0 { 0 } else { from[level][j] };
        runs.push((i, j));
        j = i;
    }
    runs.reverse();
    Some(runs)
}

/// Top edge to toe: see the module docs; `None` when the toe is not past
/// the crest.
pub fn top_to_toe(p: &SurfaceProfile, rules: &AngleRules, peak_before: f64) -> Option<AngleReading> {
    let (start, end, hmax) = walk_to_toe(p, peak_before)?;
    let crest = (start..end).take_while(|&i| p.h[i] >= rules.crest_fraction * hmax).last()?;
    let last = end - 1;
    let half = if last > 0 { 0.5 * (p.x[last] - p.x[last - 1]) } else { 0.0 };
    let (xc, hc) = (p.x[crest], p.h[crest]);
    let x_toe = p.x[last] + half;
    if x_toe <= xc {
        return None;
    }
    Some(AngleReading {
        angle_deg: (hc / (x_toe - xc)).atan().to_degrees(),
        from: (xc, hc),
        to: (x_toe, 0.0),
    })
}

/// Slope angle (degrees) of the descending part of a profile between the
/// given fractions of its peak height; `None` when fewer than three
/// stations fall in that band: the line fit of
/// [`line_fit`], whose docs give the rule. The peak is
/// the highest station at x ≤ `peak_before` (the box's end for a collapse:
/// the heap that stays against the back wall, so that a chunk of cohesive
/// soil that broke off and toppled onto the floor further out is not taken
/// for the heap).
pub fn slope_angle(
    p: &SurfaceProfile,
    low_fraction: f64,
    high_fraction: f64,
    peak_before: f64,
) -> Option<f64> {
    line_fit(p, (low_fraction, high_fraction), peak_before).map(|r| r.angle_deg)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A profile sampled at 5 mm stations from a height function, empty
    /// where it returns a height at or below zero.
    fn sampled(len: f64, f: impl Fn(f64) -> f64) -> SurfaceProfile {
        let dx = 5e-3;
        let n = (len / dx).round() as usize;
        let x: Vec<f64> = (0..n).map(|i| (i as f64 + 0.5) * dx).collect();
        let h = x.iter().map(|&x| if f(x) > 0.0 { f(x) } else { f64::NAN }).collect();
        SurfaceProfile { x, h }
    }

    /// A deterministic roughness of about a grain's size (±1.2 mm).
    fn rough(x: f64) -> f64 {
        1.2e-3 * ((x * 1777.0).sin() * 0.6 + (x * 3911.0).cos() * 0.4)
    }

    #[test]
    fn a_clean_heap_reads_its_slope_by_line_fit_and_face() {
        for angle in [25.0f64, 40.0, 53.0] {
            let t = angle.to_radians().tan();
            // Crest at 30 mm, 80 mm high, down to the floor.
            let p = sampled(0.28, |x| if x < 0.03 { 0.08 } else { 0.08 - t * (x - 0.03) });
            let r = read_angles(&p, (0.2, 0.8), &AngleRules::default(), 0.13);
            let lf = r.line_fit.unwrap().angle_deg;
            let fa = r.face.unwrap().angle_deg;
            assert!((lf - angle).abs() < 0.5, "{angle}: line fit {lf}");
            assert!((fa - angle).abs() < 1.0, "{angle}: face {fa}");
        }
    }

    #[test]
    fn a_partial_collapse_reads_its_face_where_the_line_fit_reads_the_debris() {
        // Full height 85 mm to x = 85 mm, a 60° face down to a shelf at
        // 25 mm, a shelf falling at 5° for 40 mm, then a 20° apron.
        let face_t = 60f64.to_radians().tan();
        let x_foot = 0.085 + 0.06 / face_t;
        let shelf_end = x_foot + 0.04;
        let h_shelf_end = 0.025 - 5f64.to_radians().tan() * 0.04;
        let apron_t = 20f64.to_radians().tan();
        let f = |x: f64| {
            let base = if x < 0.085 {
                0.085
            } else if x < x_foot {
                0.085 - face_t * (x - 0.085)
            } else if x < shelf_end {
                0.025 - 5f64.to_radians().tan() * (x - x_foot)
            } else {
                h_shelf_end - apron_t * (x - shelf_end)
            };
            if base > 0.0 {
                base + rough(x)
            } else {
                base
            }
        };
        let p = sampled(0.28, f);
        let r = read_angles(&p, (0.2, 0.8), &AngleRules::default(), 0.13);
        let fa = r.face.unwrap();
        assert!((fa.angle_deg - 60.0).abs() < 4.0, "face {fa:?}");
        assert!(fa.from.0 >= 0.08 && fa.to.0 <= x_foot + 0.01, "the face run lies on the face: {fa:?}");
        let lf = r.line_fit.unwrap().angle_deg;
        assert!(lf < 45.0, "the line fit reads the face and the debris together: {lf}");
        let tt = r.top_to_toe.unwrap();
        // Crest at the last station at 90 % of the peak, toe where the apron meets the floor.
        let toe = shelf_end + h_shelf_end / apron_t;
        let expect = (0.085f64 / (toe - 0.085)).atan().to_degrees();
        assert!((tt.angle_deg - expect).abs() < 3.0, "top to toe {} against {expect}", tt.angle_deg);
        assert!(tt.angle_deg < fa.angle_deg && tt.angle_deg < lf + 10.0);
    }

    #[test]
    fn the_face_is_a_fitted_run_not_the_steepest_window_of_noise() {
        // A 30° heap with grain-size roughness: windows of two stations
        // reach far steeper than 30°; the face (runs of four or more)
        // stays near the slope.
        let t = 30f64.to_radians().tan();
        let p = sampled(0.3, |x| {
            let b = 0.08 - t * x;
            if b > 0.0 {
                b + 2.0 * rough(x)
            } else {
                b
            }
        });
        let steepest_pair =
            p.h.windows(2)
                .filter(|w| !w[0].is_nan() && !w[1].is_nan())
                .map(|w| ((w[0] - w[1]) / 5e-3).atan().to_degrees())
                .fold(f64::NEG_INFINITY, f64::max);
        let fa = face(&p, &AngleRules::default(), 0.13).unwrap().angle_deg;
        assert!(steepest_pair > 40.0, "the roughness makes steep windows: {steepest_pair}");
        assert!((fa - 30.0).abs() < 4.0, "face {fa}");
    }

    #[test]
    fn the_split_is_the_least_squares_optimum() {
        // Two exact lines meeting at index 6: the split finds the corner.
        let pts: Vec<(f64, f64)> =
            (0..14).map(|i| (i as f64, if i < 6 { 10.0 } else { 9.0 - 2.0 * (i - 6) as f64 })).collect();
        let runs = best_split(&pts, 3, 4).unwrap();
        assert_eq!(runs, vec![(0, 6), (6, 14)]);
        // One exact line stays one run.
        let line: Vec<(f64, f64)> = (0..12).map(|i| (i as f64, 5.0 - 0.5 * i as f64)).collect();
        assert_eq!(best_split(&line, 3, 4).unwrap(), vec![(0, 12)]);
    }

    #[test]
    fn a_profile_with_no_soil_reads_nothing() {
        let p = SurfaceProfile { x: vec![0.0025, 0.0075], h: vec![f64::NAN, f64::NAN] };
        assert_eq!(read_angles(&p, (0.2, 0.8), &AngleRules::default(), 0.13), AngleReadings::default());
    }

    #[test]
    fn definitions_round_trip_by_name() {
        for d in AngleDefinition::ALL {
            assert_eq!(AngleDefinition::from_name(d.name()), Some(d));
            let json = serde_json::to_string(&d).unwrap();
            assert_eq!(json, format!("\"{}\"", d.name()));
        }
        assert_eq!(AngleDefinition::from_name("protractor"), None);
    }

    #[test]
    fn bad_rules_name_their_field() {
        let r = AngleRules { face_min_stations: 1, ..AngleRules::default() };
        assert_eq!(r.validate().unwrap_err().0, "face_min_stations");
        let r = AngleRules { crest_fraction: 1.5, ..AngleRules::default() };
        assert_eq!(r.validate().unwrap_err().0, "crest_fraction");
    }
}
