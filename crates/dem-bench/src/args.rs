//! The options of `dem-bench-bed` and `cargo xtask bench-bed`, and the
//! run they ask for: the bed ([`crate::bed`]) or one thread against two
//! side by side ([`crate::paired`]).

use dem_engine::{EngineError, PairKernel};

use crate::bed::{run_bed_kernel, thread_pool, BedModel, BedReport};

/// The options of `dem-bench-bed` (and of `cargo xtask bench-bed`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BedArgs {
    /// Lattice sites per edge. Default: 20 (8 000 particles).
    pub n: usize,
    /// Contact law. Default: Hertz.
    pub model: BedModel,
    /// Threads; `None` for all cores. Default: `None`.
    pub threads: Option<usize>,
    /// Untimed settling steps. Default: 20 000.
    pub settle: u64,
    /// Timed steps. Default: 5 000.
    pub steps: u64,
    /// Time one thread against `threads` (default two) on the same bed,
    /// segment by segment in turn ([`crate::paired`]). Default: false.
    pub paired: bool,
    /// The pair loop's kernel (`--kernel auto|scalar`). Default: `Auto`.
    pub kernel: PairKernel,
}

/// The largest lattice side `--n` takes: 200³ = 8 × 10⁶ particles, about
/// 2 GB of state; beyond it a mistyped particle count (`--n 2000`) would
/// ask for terabytes.
pub const MAX_SIDE: usize = 200;

impl Default for BedArgs {
    fn default() -> Self {
        Self {
            n: 20,
            model: BedModel::Hertz,
            threads: None,
            settle: 20_000,
            steps: 5_000,
            paired: false,
            kernel: PairKernel::Auto,
        }
    }
}

impl BedArgs {
    /// Parses `--n N --model hertz|jkr --threads T --settle S --steps K
    /// --kernel auto|scalar --paired` (each optional, `--opt value` or `--opt=value`; `--paired`
    /// takes no value); the error names the option and the problem.
    pub fn parse<I: IntoIterator<Item = String>>(args: I) -> Result<Self, String> {
        let mut out = Self::default();
        let mut it = args.into_iter();
        while let Some(a) = it.next() {
            let (name, inline) = match a.split_once('=') {
                Some((n, v)) => (n.to_string(), Some(v.to_string())),
                None => (a, None),
            };
            let mut value = || inline.clone().or_else(|| it.next()).ok_or(format!("{name}: missing value"));
            fn number<T: std::str::FromStr>(name: &str, v: String) -> Result<T, String> {
                v.parse().map_err(|_| format!("{name}: '{v}' is not a whole number"))
            }
            match name.as_str() {
                "--paired" if inline.is_none() => out.paired = true,
                "--paired" => return Err("--paired takes no value".into()),
                "--n" => out.n = number(&name, value()?)?,
                "--threads" => out.threads = Some(number(&name, value()?)?),
                "--settle" => out.settle = number(&name, value()?)?,
                "--steps" => out.steps = number(&name, value()?)?,
                "--model" => {
                    out.model = match value()?.as_str() {
                        "hertz" => BedModel::Hertz,
                        "jkr" => BedModel::Jkr,
                        v => return Err(format!("--model: '{v}' is neither 'hertz' nor 'jkr'")),
                    }
                }
                "--kernel" => {
                    out.kernel = match value()?.as_str() {
                        "auto" => PairKernel::Auto,
                        "scalar" => PairKernel::Scalar,
                        v => return Err(format!("--kernel: '{v}' is neither 'auto' nor 'scalar'")),
                    }
                }
                _ => {
                    return Err(format!(
                        "unknown option '{name}' (options: --n --model --threads --settle --steps --kernel --paired)"
                    ))
                }
            }
        }
        if out.n == 0 || out.steps == 0 || out.threads == Some(0) {
            return Err("--n, --steps and --threads must be at least 1".into());
        }
        if out.n > MAX_SIDE {
            return Err(format!(
                "--n: {} is the lattice's side (n³ particles: {:.1e}); at most {MAX_SIDE}",
                out.n,
                (out.n as f64).powi(3)
            ));
        }
        if out.paired && out.threads == Some(1) {
            return Err(
                "--threads: --paired compares one thread with --threads, which must be at least 2".into()
            );
        }
        Ok(out)
    }

    /// The options as `parse` reads them.
    pub fn to_args(&self) -> Vec<String> {
        let model = match self.model {
            BedModel::Hertz => "hertz",
            BedModel::Jkr => "jkr",
        };
        let mut v = vec![
            format!("--n={}", self.n),
            format!("--model={model}"),
            format!("--settle={}", self.settle),
            format!("--steps={}", self.steps),
        ];
        if let Some(t) = self.threads {
            v.push(format!("--threads={t}"));
        }
        if self.kernel == PairKernel::Scalar {
            v.push("--kernel=scalar".into());
        }
        if self.paired {
            v.push("--paired".into());
        }
        v
    }
}

/// Runs the bed as `args` say, in a thread pool of `args.threads`
/// (`args.paired` is not read: see [`run_args`]).
pub fn run_bed_with(args: &BedArgs) -> Result<BedReport, EngineError> {
    thread_pool(args.threads)?
        .install(|| run_bed_kernel(args.n, args.model, args.settle, args.steps, args.kernel))
}

/// Runs what `args` ask and gives its report as JSON: the bed
/// ([`run_bed_with`]) or, with `paired`, one thread against `threads`
/// (default 2) side by side ([`crate::paired::run_paired`]).
pub fn run_args(args: &BedArgs) -> Result<String, EngineError> {
    let json = if args.paired {
        let two = args.threads.unwrap_or(2);
        let r = crate::paired::run_paired(args.n, args.model, args.settle, args.steps, [1, two])?;
        serde_json::to_string(&r)
    } else {
        serde_json::to_string(&run_bed_with(args)?)
    };
    json.map_err(|e| EngineError::config("report", e.to_string()))
}
