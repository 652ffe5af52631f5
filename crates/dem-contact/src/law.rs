//! The extension point: a contact law is one part of a stack.
//!
//! A stack is a tuple of laws evaluated in order; each reads what the laws
//! before it wrote into [`ContactContext::forces`] (the tangential law reads
//! the friction load that the normal and cohesion laws set). Tuples are
//! monomorphised, so a stack costs no dynamic dispatch per contact.

use crate::constants::PairConstants;
use crate::context::{ContactContext, HistoryNeeds};

/// One physical effect at a contact.
pub trait ContactLaw: Send + Sync {
    /// The largest gap (m, ≥ 0) at which this law still acts between two
    /// partners of effective radius `r_eff` and these pair constants. The
    /// engine's broad phase finds pairs up to this gap; a liquid bridge
    /// returns its rupture distance. Default: 0 (acts only in contact).
    fn max_gap(&self, pair: &PairConstants, r_eff: f64) -> f64 {
        let _ = (pair, r_eff);
        0.0
    }

    /// Which optional parts of [`crate::ContactHistory`] this law reads or
    /// writes (the tangential spring, contact radius and flags are always
    /// kept). The engine stores only what the stack needs between steps, so
    /// a law that says less than it uses loses state. Default:
    /// [`HistoryNeeds::ALL`], safe for a law that does not say.
    fn history_needs(&self) -> HistoryNeeds {
        HistoryNeeds::ALL
    }

    /// Adds this law's forces to `ctx.forces`, updating `ctx.history`.
    fn evaluate(&self, ctx: &mut ContactContext<'_>);

    /// Whether this law never changes a contact's forces or history (the
    /// unit law `()`). Default: false.
    fn is_noop(&self) -> bool {
        false
    }

    /// The standard law, when this stack is exactly that law (stacked with
    /// no-ops only): the engine may then evaluate its sphere-sphere
    /// contacts four at a time ([`crate::ContactsX4`]), with the same bits.
    /// Default: `None` (every contact through [`Self::evaluate`]).
    fn as_standard(&self) -> Option<&crate::HertzMindlinJkr> {
        None
    }
}

impl ContactLaw for () {
    fn history_needs(&self) -> HistoryNeeds {
        HistoryNeeds::NONE
    }

    fn is_noop(&self) -> bool {
        true
    }

    #[inline]
    fn evaluate(&self, _ctx: &mut ContactContext<'_>) {}
}

/// The standard law of a stack whose members are it once and no-ops
/// otherwise (each member as its `as_standard` and `is_noop`).
fn only_standard<'a>(
    members: impl IntoIterator<Item = (Option<&'a crate::HertzMindlinJkr>, bool)>,
) -> Option<&'a crate::HertzMindlinJkr> {
    let mut found = None;
    for (standard, noop) in members {
        match standard {
            Some(l) if found.is_none() => found = Some(l),
            _ if noop => {}
            _ => return None,
        }
    }
    found
}

macro_rules! tuple_law {
    ($($name:ident),+) => {
        impl<$($name: ContactLaw),+> ContactLaw for ($($name,)+) {
            fn max_gap(&self, pair: &PairConstants, r_eff: f64) -> f64 {
                #[allow(non_snake_case)]
                let ($($name,)+) = self;
                let mut g = 0.0f64;
                $( g = g.max($name.max_gap(pair, r_eff)); )+
                g
            }

            fn history_needs(&self) -> HistoryNeeds {
                #[allow(non_snake_case)]
                let ($($name,)+) = self;
                let mut n = HistoryNeeds::NONE;
                $( n = n.union($name.history_needs()); )+
                n
            }

            #[inline]
            fn evaluate(&self, ctx: &mut ContactContext<'_>) {
                #[allow(non_snake_case)]
                let ($($name,)+) = self;
                $( $name.evaluate(ctx); )+
            }

            fn is_noop(&self) -> bool {
                #[allow(non_snake_case)]
                let ($($name,)+) = self;
                true $( && $name.is_noop() )+
            }

            fn as_standard(&self) -> Option<&crate::HertzMindlinJkr> {
                #[allow(non_snake_case)]
                let ($($name,)+) = self;
                only_standard([$( ($name.as_standard(), $name.is_noop()) ),+])
            }
        }
    };
}

tuple_law!(A);
tuple_law!(A, B);
tuple_law!(A, B, C);
tuple_law!(A, B, C, D);
tuple_law!(A, B, C, D, E);
tuple_law!(A, B, C, D, E, F);
tuple_law!(A, B, C, D, E, F, G);
tuple_law!(A, B, C, D, E, F, G, H);

impl<L: ContactLaw + ?Sized> ContactLaw for &L {
    fn max_gap(&self, pair: &PairConstants, r_eff: f64) -> f64 {
        (**self).max_gap(pair, r_eff)
    }
    fn history_needs(&self) -> HistoryNeeds {
        (**self).history_needs()
    }
    #[inline]
    fn evaluate(&self, ctx: &mut ContactContext<'_>) {
        (**self).evaluate(ctx)
    }
    fn is_noop(&self) -> bool {
        (**self).is_noop()
    }
    fn as_standard(&self) -> Option<&crate::HertzMindlinJkr> {
        (**self).as_standard()
    }
}

/// A slice of laws is a stack decided at run time (a user's effects chosen
/// by name, `&[&dyn ContactLaw]`): each is evaluated in order. It costs a
/// virtual call per law and contact, so the built-in stack stays a tuple.
impl<L: ContactLaw> ContactLaw for [L] {
    fn max_gap(&self, pair: &PairConstants, r_eff: f64) -> f64 {
        self.iter().map(|l| l.max_gap(pair, r_eff)).fold(0.0, f64::max)
    }
    fn history_needs(&self) -> HistoryNeeds {
        self.iter().fold(HistoryNeeds::NONE, |n, l| n.union(l.history_needs()))
    }
    #[inline]
    fn evaluate(&self, ctx: &mut ContactContext<'_>) {
        for l in self {
            l.evaluate(ctx);
        }
    }
    /// An empty slice is a no-op (the calibration's runs without user
    /// effects stack one).
    fn is_noop(&self) -> bool {
        self.iter().all(|l| l.is_noop())
    }
    fn as_standard(&self) -> Option<&crate::HertzMindlinJkr> {
        only_standard(self.iter().map(|l| (l.as_standard(), l.is_noop())))
    }
}

/// Evaluates `law` for one pair and returns the forces it produced.
///
/// The engine's contact loop and the tests both go through this function,
/// so what is tested is what runs.
#[inline]
pub fn evaluate<L: ContactLaw + ?Sized>(
    law: &L,
    pair: &PairConstants,
    geometry: crate::ContactGeometry,
    kinematics: crate::ContactKinematics,
    dt: f64,
    history: &mut crate::ContactHistory,
) -> crate::ContactForces {
    let mut ctx = ContactContext { pair, geometry, kinematics, dt, history, forces: Default::default() };
    law.evaluate(&mut ctx);
    ctx.forces
}
